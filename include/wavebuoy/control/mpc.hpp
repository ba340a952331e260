// Model-predictive control of a heaving body's linear PTO force (docs/model.md §17.4): the
// linear Cummins model discretised exactly over the control step, the absorbed energy over the
// horizon maximised as a convex QP under force, force-rate, position and velocity bounds, solved
// by Clp (COIN-OR, docs/dependencies.md).
//
// A plain library object: it knows nothing of the integrators or of the configuration file. The
// caller gives the state and the predicted excitation at each control tick and applies u_0 (ZOH).
#pragma once

#include <cstddef>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "wavebuoy/model/radiation.hpp"

namespace wavebuoy::control {

// The linear heave model the MPC predicts with (docs/model.md §17.4):
//   (m + A_inf) zeta'' = -C zeta - F_mem(r) + F_e(t) - u,    r' = A_r r + B_r zeta'
// zeta = z - z_eq [m]; u = the PTO force [N]: the force the PTO exerts on the buoy is -u, so the
// absorbed power is u zeta'. F_mem and r are RadiationModel's (its force/derivative layout: the
// modes in order, 1 state per real mode, 2 per oscillating one).
struct MpcModel {
  double mass = 0.0;         // m + A_inf [kg], > 0
  double stiffness = 0.0;    // C [N/m], > 0 (hydrostatic C33 + any PTO spring kept outside)
  RadiationModel radiation;  // its added_mass_inf is NOT added again: `mass` already holds it
};

// How Clp solves each QP (docs/dependencies.md, "The MPC's QP solver", for the measurements):
//   barrier         Clp's primal-dual interior point (ClpSimplex::barrier, no crossover),
//                   cold-started at every solve: robust, and with the lazy state rows the faster
//                   (0.56 ms against 0.97 ms per solve on the WEC-Sim case); the default.
//   primal_simplex  Clp's quadratic primal simplex (reduced gradient), warm-started from the
//                   basis of the previous solve; when it ends without proving optimality (it can
//                   stall at its iteration limit on long horizons with many active bounds), the
//                   barrier re-solves the same QP (MpcSolution::fallback).
enum class MpcAlgorithm { barrier, primal_simplex };

struct MpcOptions {
  static constexpr double inf = std::numeric_limits<double>::infinity();
  double dt = 0.5;              // control.mpc_dt [s]: the prediction step; u is held (ZOH) over it
  double horizon = 15.0;        // control.horizon [s]: N = round(horizon / dt) steps
  double max_force = inf;       // control.max_force [N]: |u_k| <= max_force
  double max_force_rate = inf;  // control.max_force_rate [N/s]: |u_k - u_{k-1}| <= rate dt
  double max_position = inf;    // control.max_position [m]: |zeta_k| <= max_position, k = 1..N
  double max_velocity = inf;    // control.max_velocity [m/s]: |zeta'_k| <= max_velocity
  // The library options below have no configuration key (invalid values throw
  // std::invalid_argument naming the field).
  // regularisation [-]: the convexifying force penalty (docs/model.md §17.4). The QP
  // maximises  E(u) - regularisation * dt * sum_k u_k^2 / Z_ref,  Z_ref = sqrt(mass * stiffness)
  // [N s/m] (the body's characteristic impedance); the reported energy is E(u) itself.
  double regularisation = 1e-3;
  // max_iterations: the primal simplex's iteration limit per Clp solve (then the barrier takes
  // over). (The barrier has Clp's own, 200.)
  int max_iterations = 200;
  MpcAlgorithm algorithm = MpcAlgorithm::barrier;
  // lazy_state_rows: the position/velocity rows as an active set (docs/model.md §17.4): Clp
  // gets the force and rate bounds and only the state rows active or nearly active along the
  // previous plan; rows the solution violates are added and the QP re-solved until every state
  // bound holds (the same optimum as the full QP). false: every row at every solve.
  bool lazy_state_rows = true;
};

// The size of each kind of constraint violation in a predicted trajectory, in the bound's unit
// (0 when the bound holds or is infinite).
struct MpcViolations {
  double force = 0.0;       // [N]
  double force_rate = 0.0;  // [N/s]
  double position = 0.0;    // [m]
  double velocity = 0.0;    // [m/s]
};

struct MpcSolution {
  std::vector<double> force;      // u_0 .. u_{N-1} [N]
  double predicted_energy = 0.0;  // absorbed energy sum_k int u_k zeta' dt over the horizon [J]
  int iterations = 0;             // Clp's, over all rounds
  int rounds = 0;                 // Clp solves (lazy state rows: 1 + the re-solves; 0 if none)
  std::size_t state_rows = 0;     // position/velocity rows in the last QP solved (of 2N)
  bool fallback = false;          // primal_simplex did not prove optimality; the barrier took over
  double solve_seconds = 0.0;     // wall time of solve() (building the QP and Clp)
  bool optimal = false;           // Clp proved optimality; else `status` says why
  std::string status;             // "optimal", "primal infeasible", "iteration limit", ...
  // max over the predicted constraints of violation / bound (dimensionless), and by kind.
  double max_violation = 0.0;
  MpcViolations violations;
};

// The QP of one solve, dense, in physical units (u in N, energies in J):
//   minimise 1/2 u^T H u + c^T u   (= penalty - absorbed energy + const)
//   subject to  u_lower <= u <= u_upper,  row_lower <= A u <= row_upper  (A row-major).
// H is the same at every solve; for tests and for measuring other solvers (bench/).
struct MpcQp {
  std::size_t n = 0, rows = 0;
  std::vector<double> hessian;  // n x n, symmetric
  std::vector<double> linear;   // n
  std::vector<double> u_lower, u_upper;
  std::vector<double> a;  // rows x n
  std::vector<double> row_lower, row_upper;
  // The absorbed energy of u is  energy_constant + energy_linear^T u + u^T energy_quadratic u
  // (energy_quadratic n x n, lower triangular, not symmetrised).
  double energy_constant = 0.0;
  std::vector<double> energy_linear, energy_quadratic;
};

class MpcController {
 public:
  // Throws wavebuoy::ConfigError naming the control.* key on bad options (dt <= 0, horizon < dt,
  // a negative or NaN bound), naming buoy.mass / pto.stiffness on a model that is not a stable
  // mass-spring (mass <= 0, stiffness <= 0), and std::invalid_argument naming the MpcOptions
  // field for the library options (regularisation <= 0 or too small to make the Hessian positive
  // definite, max_iterations < 1, an algorithm out of range).
  MpcController(const MpcModel& model, const MpcOptions& options);
  ~MpcController();
  MpcController(MpcController&&) noexcept;
  MpcController& operator=(MpcController&&) noexcept;
  MpcController(const MpcController&) = delete;
  MpcController& operator=(const MpcController&) = delete;

  [[nodiscard]] std::size_t steps() const;       // N
  [[nodiscard]] std::size_t state_size() const;  // 2 + radiation order
  [[nodiscard]] const MpcOptions& options() const;
  // The smallest eigenvalue of the unregularised Hessian -(W + W^T) of -E(u), relative to its
  // largest: >= 0 for a passive body up to discretisation and rounding (docs/model.md §17.4).
  [[nodiscard]] double hessian_min_eigenvalue_relative() const;

  // One step of the discrete model: the state after dt from `state` under force u (held) and
  // the excitation going linearly from f0 to f1 (first-order hold).
  [[nodiscard]] std::vector<double> step(std::span<const double> state, double u, double f0,
                                         double f1) const;
  // The exact absorbed energy int_0^dt u zeta' dt of that step [J].
  [[nodiscard]] double step_energy(std::span<const double> state, double u, double f0,
                                   double f1) const;

  // state = (zeta, zeta', r...) (state_size() values), excitation = F_e at t_0 + k dt for
  // k = 0..N (N + 1 values: perfect prediction), previous_force = the force applied over the
  // previous step (u_{-1} of the rate constraint on u_0). The Clp model is kept between solves
  // (the linear term, the bounds and the lazy state rows change); primal_simplex starts from the
  // last basis.
  // Never throws on a failed solve: optimal = false and the status (the caller decides); throws
  // std::invalid_argument on spans of the wrong size or non-finite inputs.
  const MpcSolution& solve(std::span<const double> state, std::span<const double> excitation,
                           double previous_force);
  [[nodiscard]] MpcQp build_qp(std::span<const double> state, std::span<const double> excitation,
                               double previous_force) const;
  // The predicted trajectory x_0 .. x_N (row-major, (N + 1) x state_size()) under `force`.
  [[nodiscard]] std::vector<double> predict(std::span<const double> state,
                                            std::span<const double> excitation,
                                            std::span<const double> force) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wavebuoy::control
