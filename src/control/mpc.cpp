// docs/model.md §17.4: the MPC of the linear PTO force. The discrete model is the exact ZOH (force)
// / first-order-hold (excitation) discretisation of the continuous linear model, from one matrix
// exponential of an augmented matrix that also integrates the state over the step (for the
// energy); the QP is solved by Clp (its barrier by default), with the position and velocity rows
// as an active set ("lazy state rows"): only those active or nearly active along the previous
// plan are given to Clp, and those the solution violates are added and the QP re-solved.
#include "wavebuoy/control/mpc.hpp"

#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "wavebuoy/errors.hpp"

namespace wavebuoy::control {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

[[noreturn]] void bad_option(const std::string& key, const std::string& message) {
  throw ConfigError(SourceLocation{"MPC options", 0, 0}, key, key + " " + message);
}

// A library option with no configuration key (MpcOptions::regularisation, ...).
[[noreturn]] void bad_library_option(const std::string& field, const std::string& message) {
  throw std::invalid_argument("MpcOptions::" + field + " " + message);
}

// Lazy state rows (docs/model.md §17.4): a row of the previous plan within this fraction of its
// bound starts in the working set; a row outside it is added when its bound is exceeded by more
// than kRowTolerance (relative); after kMaxLazyRounds rounds the next one has every row.
constexpr double kNearlyActive = 0.05;
constexpr double kRowTolerance = 1e-9;
constexpr int kMaxLazyRounds = 8;

// A bound: > 0, possibly infinite; NaN and <= 0 refused.
void check_bound(double value, const std::string& key) {
  if (std::isnan(value) || value <= 0.0) {
    bad_option(key, "must be > 0 (infinite for no bound), got " + std::to_string(value));
  }
}

Index ix(std::size_t i) {
  return static_cast<Index>(i);
}

}  // namespace

struct MpcController::Impl {
  MpcModel model;
  MpcOptions opt;
  std::size_t n = 0;  // state size
  std::size_t steps = 0;
  // x_{k+1} = phi x_k + gu u_k + gf0 F_k + gf1 F_{k+1};
  // energy of step k = u_k (hx . x_k + hu u_k + hf0 F_k + hf1 F_{k+1}).
  MatrixXd phi;
  VectorXd gu, gf0, gf1, hx;
  double hu = 0.0, hf0 = 0.0, hf1 = 0.0;
  std::vector<VectorXd> impulse;  // impulse[d] = phi^(d-1) gu, d = 1..N (impulse[0] unused)
  MatrixXd w;                     // energy = g^T u + u^T w u, w lower triangular
  MatrixXd hessian;               // of 1/2 u^T H u - g^T u, regularised
  double min_eig_relative = 0.0;
  double z_ref = 0.0;
  // Clp's scaling: u = force_scale * y, objective / objective_scale; rows / their bound.
  double force_scale = 1.0, objective_scale = 1.0;
  // The force-rate rows (Clp's rows 0 .. rate_rows - 1, bounds -1, 1 once for all).
  std::size_t rate_rows = 0;
  // The position/velocity rows, one per finite bound and step k = 1..N (contiguous in k for each
  // component): state row i bounds x_{k}(comp) by bound, scaled: coef.row(i) . y + free / bound.
  std::vector<int> srow_comp;
  std::vector<std::size_t> srow_step;
  std::vector<double> srow_bound;
  MatrixXd srow_coef;  // rows x N
  // The working set: the state rows in the Clp model (added and deleted with addRows /
  // deleteRows: measured faster than keeping every row with infinite bounds on those outside,
  // docs/performance.md); Clp row rate_rows + r is state row model_rows[r].
  std::vector<char> in_model;
  std::vector<int> model_rows;
  std::vector<double> last_ratio;  // |x_k(comp)| / bound along the previous solve's plan
  bool reset_basis = false;
  ClpSimplex clp;
  MpcSolution solution;

  void discretise();
  void build_clp();
  [[nodiscard]] VectorXd free_response(const VectorXd& x0, std::span<const double> f,
                                       std::vector<VectorXd>& a) const;
  void check_inputs(std::span<const double> state, std::span<const double> excitation,
                    double previous_force) const;
  void fill_violations(const std::vector<VectorXd>& a, double previous_force, MpcSolution& s) const;
  // Puts the state rows `want` in the Clp model with the bounds of this solve.
  void set_state_rows(const std::vector<char>& want, const VectorXd& free_scaled);
  // One Clp solve of the model as it stands (primal simplex falling back to the barrier);
  // the scaled solution into y; true when optimal.
  bool run_clp(MpcSolution& sol, VectorXd& y);
  void solve_lazy(const VectorXd& free_scaled);  // into `solution`
};

void MpcController::Impl::discretise() {
  const std::size_t nr = model.radiation.order();
  n = 2 + nr;
  const double m = model.mass;
  MatrixXd a = MatrixXd::Zero(ix(n), ix(n));
  VectorXd bu = VectorXd::Zero(ix(n)), bf = VectorXd::Zero(ix(n));
  a(0, 1) = 1.0;
  a(1, 0) = -model.stiffness / m;
  bu(1) = -1.0 / m;
  bf(1) = 1.0 / m;
  Index o = 2;
  for (const RadiationMode& md : model.radiation.modes) {
    a(1, o) = -md.c1 / m;
    a(o, o) = md.sigma;
    a(o, 1) = 1.0;
    if (md.omega > 0.0) {
      a(1, o + 1) = -md.c2 / m;
      a(o, o + 1) = -md.omega;
      a(o + 1, o) = md.omega;
      a(o + 1, o + 1) = md.sigma;
      o += 2;
    } else {
      o += 1;
    }
  }
  // Augmented state (x, u, p, q, I): x' = A x + bu u + bf p, p' = q / dt (p(0) = F_k,
  // q = F_{k+1} - F_k: the first-order hold), u' = q' = 0, I' = x.
  const Index nn = ix(n), mm = 2 * nn + 3;
  const double dt = opt.dt;
  MatrixXd aug = MatrixXd::Zero(mm, mm);
  aug.topLeftCorner(nn, nn) = a;
  aug.block(0, nn, nn, 1) = bu;
  aug.block(0, nn + 1, nn, 1) = bf;
  aug(nn + 1, nn + 2) = 1.0 / dt;
  aug.block(nn + 3, 0, nn, nn) = MatrixXd::Identity(nn, nn);
  const MatrixXd e = (aug * dt).exp();
  phi = e.topLeftCorner(nn, nn);
  gu = e.block(0, nn, nn, 1);
  const VectorXd gp = e.block(0, nn + 1, nn, 1), gq = e.block(0, nn + 2, nn, 1);
  gf0 = gp - gq;
  gf1 = gq;
  // The integral of zeta' over the step: row 1 of the I block.
  hx = e.block(nn + 4, 0, 1, nn).transpose();
  hu = e(nn + 4, nn);
  const double hp = e(nn + 4, nn + 1), hq = e(nn + 4, nn + 2);
  hf0 = hp - hq;
  hf1 = hq;

  impulse.assign(steps + 1, VectorXd::Zero(nn));
  if (steps >= 1) impulse[1] = gu;
  for (std::size_t d = 2; d <= steps; ++d) impulse[d] = phi * impulse[d - 1];
  const Index nu = ix(steps);
  w = MatrixXd::Zero(nu, nu);
  for (std::size_t k = 0; k < steps; ++k) {
    w(ix(k), ix(k)) = hu;
    for (std::size_t j = 0; j < k; ++j) w(ix(k), ix(j)) = hx.dot(impulse[k - j]);
  }
  const MatrixXd raw = -(w + w.transpose());
  Eigen::SelfAdjointEigenSolver<MatrixXd> eig(raw, Eigen::EigenvaluesOnly);
  const double lmax = eig.eigenvalues().cwiseAbs().maxCoeff();
  min_eig_relative = lmax > 0.0 ? eig.eigenvalues().minCoeff() / lmax : 0.0;
  z_ref = std::sqrt(model.mass * model.stiffness);
  hessian = raw + MatrixXd::Identity(nu, nu) * (2.0 * opt.regularisation * dt / z_ref);
  Eigen::SelfAdjointEigenSolver<MatrixXd> eig2(hessian, Eigen::EigenvaluesOnly);
  if (!(eig2.eigenvalues().minCoeff() > 0.0)) {
    bad_library_option(
        "regularisation",
        "is too small to make the MPC's QP convex: the Hessian's smallest eigenvalue is " +
            std::to_string(eig.eigenvalues().minCoeff()) + " against the penalty's " +
            std::to_string(2.0 * opt.regularisation * dt / z_ref));
  }
}

VectorXd MpcController::Impl::free_response(const VectorXd& x0, std::span<const double> f,
                                            std::vector<VectorXd>& a) const {
  a.resize(steps + 1);
  a[0] = x0;
  VectorXd g(ix(steps));
  for (std::size_t k = 0; k < steps; ++k) {
    g(ix(k)) = hx.dot(a[k]) + hf0 * f[k] + hf1 * f[k + 1];
    a[k + 1] = phi * a[k] + gf0 * f[k] + gf1 * f[k + 1];
  }
  return g;
}

MpcController::MpcController(const MpcModel& model, const MpcOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.model = model;
  s.opt = options;
  const MpcOptions& o = options;
  if (!(std::isfinite(o.dt) && o.dt > 0.0)) {
    bad_option("control.mpc_dt", "must be a finite number > 0 [s], got " + std::to_string(o.dt));
  }
  if (!(std::isfinite(o.horizon) && o.horizon >= o.dt)) {
    bad_option("control.horizon", "must be finite and >= control.mpc_dt (" + std::to_string(o.dt) +
                                      " s), got " + std::to_string(o.horizon));
  }
  const double nsteps = std::round(o.horizon / o.dt);
  if (nsteps > 2000.0) {
    bad_option("control.horizon",
               "/ control.mpc_dt gives " + std::to_string(nsteps) + " steps: at most 2000");
  }
  check_bound(o.max_force, "control.max_force");
  check_bound(o.max_force_rate, "control.max_force_rate");
  check_bound(o.max_position, "control.max_position");
  check_bound(o.max_velocity, "control.max_velocity");
  if (!(std::isfinite(o.regularisation) && o.regularisation > 0.0)) {
    bad_library_option("regularisation",
                       "must be a finite number > 0, got " + std::to_string(o.regularisation));
  }
  if (o.max_iterations < 1) {
    bad_library_option("max_iterations", "must be >= 1, got " + std::to_string(o.max_iterations));
  }
  if (o.algorithm != MpcAlgorithm::barrier && o.algorithm != MpcAlgorithm::primal_simplex) {
    bad_library_option("algorithm", "is not an MpcAlgorithm (" +
                                        std::to_string(static_cast<int>(o.algorithm)) + ")");
  }
  if (!(std::isfinite(model.mass) && model.mass > 0.0)) {
    throw ConfigError(
        SourceLocation{"MPC model", 0, 0}, "buoy.mass",
        "the MPC model's mass m + A_inf must be > 0, got " + std::to_string(model.mass));
  }
  if (!(std::isfinite(model.stiffness) && model.stiffness > 0.0)) {
    throw ConfigError(SourceLocation{"MPC model", 0, 0}, "pto.stiffness",
                      "the MPC model's stiffness C33 + pto.stiffness must be > 0 (a statically "
                      "stable body), got " +
                          std::to_string(model.stiffness));
  }
  s.steps = static_cast<std::size_t>(nsteps);
  s.discretise();
  s.build_clp();
}

MpcController::~MpcController() = default;
MpcController::MpcController(MpcController&&) noexcept = default;
MpcController& MpcController::operator=(MpcController&&) noexcept = default;

std::size_t MpcController::steps() const {
  return impl_->steps;
}
std::size_t MpcController::state_size() const {
  return impl_->n;
}
const MpcOptions& MpcController::options() const {
  return impl_->opt;
}
double MpcController::hessian_min_eigenvalue_relative() const {
  return impl_->min_eig_relative;
}

std::vector<double> MpcController::step(std::span<const double> state, double u, double f0,
                                        double f1) const {
  const Impl& s = *impl_;
  if (state.size() != s.n) throw std::invalid_argument("MpcController::step: wrong state size");
  const Eigen::Map<const VectorXd> x(state.data(), ix(s.n));
  const VectorXd y = s.phi * x + s.gu * u + s.gf0 * f0 + s.gf1 * f1;
  return {y.data(), y.data() + y.size()};
}

double MpcController::step_energy(std::span<const double> state, double u, double f0,
                                  double f1) const {
  const Impl& s = *impl_;
  if (state.size() != s.n) {
    throw std::invalid_argument("MpcController::step_energy: wrong state size");
  }
  const Eigen::Map<const VectorXd> x(state.data(), ix(s.n));
  return u * (s.hx.dot(x) + s.hu * u + s.hf0 * f0 + s.hf1 * f1);
}

void MpcController::Impl::check_inputs(std::span<const double> state,
                                       std::span<const double> excitation,
                                       double previous_force) const {
  if (state.size() != n) {
    throw std::invalid_argument("MPC: the state has " + std::to_string(state.size()) +
                                " values, the model " + std::to_string(n));
  }
  if (excitation.size() != steps + 1) {
    throw std::invalid_argument("MPC: the excitation has " + std::to_string(excitation.size()) +
                                " values, the horizon needs N + 1 = " + std::to_string(steps + 1));
  }
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!std::all_of(state.begin(), state.end(), finite) ||
      !std::all_of(excitation.begin(), excitation.end(), finite) ||
      !std::isfinite(previous_force)) {
    throw std::invalid_argument("MPC: a state, excitation or previous force is not finite");
  }
}

MpcQp MpcController::build_qp(std::span<const double> state, std::span<const double> excitation,
                              double previous_force) const {
  const Impl& s = *impl_;
  s.check_inputs(state, excitation, previous_force);
  const std::size_t nu = s.steps;
  MpcQp qp;
  qp.n = nu;
  std::vector<VectorXd> a;
  const VectorXd g =
      s.free_response(Eigen::Map<const VectorXd>(state.data(), ix(s.n)), excitation, a);
  qp.hessian.resize(nu * nu);
  qp.energy_quadratic.resize(nu * nu);
  for (std::size_t i = 0; i < nu; ++i) {
    for (std::size_t j = 0; j < nu; ++j) {
      qp.hessian[i * nu + j] = s.hessian(ix(i), ix(j));
      qp.energy_quadratic[i * nu + j] = s.w(ix(i), ix(j));
    }
  }
  qp.linear.resize(nu);
  qp.energy_linear.resize(nu);
  for (std::size_t i = 0; i < nu; ++i) {
    qp.linear[i] = -g(ix(i));
    qp.energy_linear[i] = g(ix(i));
  }
  const MpcOptions& o = s.opt;
  qp.u_lower.assign(nu, -o.max_force);
  qp.u_upper.assign(nu, o.max_force);
  const double dr = o.max_force_rate * o.dt;
  if (std::isfinite(dr)) {
    qp.u_lower[0] = std::max(qp.u_lower[0], previous_force - dr);
    qp.u_upper[0] = std::min(qp.u_upper[0], previous_force + dr);
  }
  const auto add_row = [&](const std::vector<double>& coef, double lo, double hi) {
    qp.a.insert(qp.a.end(), coef.begin(), coef.end());
    qp.row_lower.push_back(lo);
    qp.row_upper.push_back(hi);
    ++qp.rows;
  };
  std::vector<double> coef(nu);
  if (std::isfinite(dr)) {
    for (std::size_t k = 1; k < nu; ++k) {
      std::fill(coef.begin(), coef.end(), 0.0);
      coef[k] = 1.0;
      coef[k - 1] = -1.0;
      add_row(coef, -dr, dr);
    }
  }
  for (const int comp : {0, 1}) {
    const double bound = comp == 0 ? o.max_position : o.max_velocity;
    if (!std::isfinite(bound)) continue;
    for (std::size_t k = 1; k <= nu; ++k) {
      std::fill(coef.begin(), coef.end(), 0.0);
      for (std::size_t j = 0; j < k; ++j) coef[j] = s.impulse[k - j](comp);
      const double free = a[k](comp);
      add_row(coef, -bound - free, bound - free);
    }
  }
  return qp;
}

void MpcController::Impl::build_clp() {
  const MpcOptions& o = opt;
  const std::size_t nu = steps;
  force_scale = std::isfinite(o.max_force) ? o.max_force : z_ref * 1.0;  // 1 m/s
  objective_scale = hessian.diagonal().cwiseAbs().maxCoeff() * force_scale * force_scale;
  // The state rows, scaled by 1 / bound (the same at every solve; their bounds change).
  for (const int comp : {0, 1}) {
    const double bound = comp == 0 ? o.max_position : o.max_velocity;
    if (!std::isfinite(bound)) continue;
    for (std::size_t k = 1; k <= nu; ++k) {
      srow_comp.push_back(comp);
      srow_step.push_back(k);
      srow_bound.push_back(bound);
    }
  }
  const std::size_t ns = srow_comp.size();
  srow_coef = MatrixXd::Zero(ix(ns), ix(nu));
  for (std::size_t i = 0; i < ns; ++i) {
    for (std::size_t j = 0; j < srow_step[i]; ++j) {
      srow_coef(ix(i), ix(j)) =
          impulse[srow_step[i] - j](srow_comp[i]) * force_scale / srow_bound[i];
    }
  }
  last_ratio.assign(ns, 0.0);
  in_model.assign(ns, 0);
  model_rows.clear();
  // The rate rows; the state rows come and go at each solve (set_state_rows).
  const double dr = o.max_force_rate * o.dt;
  std::vector<int> rows, cols;
  std::vector<double> vals;
  std::size_t r = 0;
  const auto push = [&](std::size_t row, std::size_t col, double v) {
    if (v == 0.0) return;
    rows.push_back(static_cast<int>(row));
    cols.push_back(static_cast<int>(col));
    vals.push_back(v);
  };
  rate_rows = 0;
  if (std::isfinite(dr)) {
    for (std::size_t k = 1; k < nu; ++k, ++r) {
      const double sc = force_scale / dr;
      push(r, k, sc);
      push(r, k - 1, -sc);
    }
    rate_rows = r;
  }
  const std::size_t nrows = r;
  CoinPackedMatrix matrix(true, rows.data(), cols.data(), vals.data(),
                          static_cast<CoinBigIndex>(vals.size()));
  matrix.setDimensions(static_cast<int>(nrows), static_cast<int>(nu));
  const std::vector<double> col_lo(nu, -COIN_DBL_MAX), col_hi(nu, COIN_DBL_MAX), obj(nu, 0.0);
  const std::vector<double> row_lo(nrows, -1.0), row_hi(nrows, 1.0);
  clp.setLogLevel(0);
  clp.loadProblem(matrix, col_lo.data(), col_hi.data(), obj.data(), row_lo.data(), row_hi.data());
  // The Hessian in Clp's convention 1/2 y^T Q y, upper triangle (column-ordered; Clp treats a
  // half-stored Q as symmetric).
  std::vector<CoinBigIndex> start(nu + 1, 0);
  std::vector<int> qcol;
  std::vector<double> qval;
  const double qs = force_scale * force_scale / objective_scale;
  for (std::size_t j = 0; j < nu; ++j) {
    for (std::size_t i = j; i < nu; ++i) {
      const double v = hessian(ix(j), ix(i)) * qs;
      if (v != 0.0) {
        qcol.push_back(static_cast<int>(i));
        qval.push_back(v);
      }
    }
    start[j + 1] = static_cast<CoinBigIndex>(qcol.size());
  }
  clp.loadQuadraticObjective(static_cast<int>(nu), start.data(), qcol.data(), qval.data());
  clp.setMaximumIterations(o.max_iterations);
  clp.scaling(0);
  clp.setOptimizationDirection(1.0);
}

void MpcController::Impl::set_state_rows(const std::vector<char>& want,
                                         const VectorXd& free_scaled) {
  const std::size_t ns = want.size();
  // Drop the rows no longer wanted, then add the new ones at the end.
  std::vector<int> drop;
  std::vector<int> kept;
  for (std::size_t r = 0; r < model_rows.size(); ++r) {
    const auto i = static_cast<std::size_t>(model_rows[r]);
    if (want[i] == 0) {
      drop.push_back(static_cast<int>(rate_rows + r));
      in_model[i] = 0;
    } else {
      kept.push_back(model_rows[r]);
    }
  }
  if (!drop.empty()) {
    clp.deleteRows(static_cast<int>(drop.size()), drop.data());
    model_rows = kept;
  }
  double* row_lo = clp.rowLower();
  double* row_hi = clp.rowUpper();
  for (std::size_t r = 0; r < model_rows.size(); ++r) {
    const auto i = static_cast<Index>(model_rows[r]);
    row_lo[rate_rows + r] = -1.0 - free_scaled(i);
    row_hi[rate_rows + r] = 1.0 - free_scaled(i);
  }
  std::vector<double> lo, hi, el;
  std::vector<CoinBigIndex> start{0};
  std::vector<int> col;
  for (std::size_t i = 0; i < ns; ++i) {
    if (want[i] == 0 || in_model[i] != 0) continue;
    for (std::size_t j = 0; j < srow_step[i]; ++j) {
      const double v = srow_coef(ix(i), ix(j));
      if (v == 0.0) continue;
      col.push_back(static_cast<int>(j));
      el.push_back(v);
    }
    start.push_back(static_cast<CoinBigIndex>(el.size()));
    lo.push_back(-1.0 - free_scaled(ix(i)));
    hi.push_back(1.0 - free_scaled(ix(i)));
    in_model[i] = 1;
    model_rows.push_back(static_cast<int>(i));
  }
  if (!lo.empty()) {
    clp.addRows(static_cast<int>(lo.size()), lo.data(), hi.data(), start.data(), col.data(),
                el.data());
  }
}

void MpcController::Impl::fill_violations(const std::vector<VectorXd>& a, double previous_force,
                                          MpcSolution& sol) const {
  MpcViolations v;
  double rel = 0.0;
  const MpcOptions& o = opt;
  const auto over = [](double value, double bound) {
    return std::isfinite(bound) ? std::max(0.0, std::abs(value) - bound) : 0.0;
  };
  double prev = previous_force;
  for (std::size_t k = 0; k < steps; ++k) {
    const double u = sol.force[k];
    v.force = std::max(v.force, over(u, o.max_force));
    v.force_rate = std::max(v.force_rate, over((u - prev) / o.dt, o.max_force_rate));
    prev = u;
  }
  // x_k = a_k + sum_j impulse[k - j] u_j
  for (std::size_t k = 1; k <= steps; ++k) {
    VectorXd x = a[k];
    for (std::size_t j = 0; j < k; ++j) x += impulse[k - j] * sol.force[j];
    v.position = std::max(v.position, over(x(0), o.max_position));
    v.velocity = std::max(v.velocity, over(x(1), o.max_velocity));
  }
  if (std::isfinite(o.max_force)) rel = std::max(rel, v.force / o.max_force);
  if (std::isfinite(o.max_force_rate)) rel = std::max(rel, v.force_rate / o.max_force_rate);
  if (std::isfinite(o.max_position)) rel = std::max(rel, v.position / o.max_position);
  if (std::isfinite(o.max_velocity)) rel = std::max(rel, v.velocity / o.max_velocity);
  sol.violations = v;
  sol.max_violation = rel;
}

const MpcSolution& MpcController::solve(std::span<const double> state,
                                        std::span<const double> excitation, double previous_force) {
  Impl& s = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  s.check_inputs(state, excitation, previous_force);
  const std::size_t nu = s.steps;
  const MpcOptions& o = s.opt;
  std::vector<VectorXd> a;
  const VectorXd g =
      s.free_response(Eigen::Map<const VectorXd>(state.data(), ix(s.n)), excitation, a);
  // u_0's rate bound is a column bound.
  double lo0 = -o.max_force, hi0 = o.max_force;
  const double dr = o.max_force_rate * o.dt;
  if (std::isfinite(dr)) {
    lo0 = std::max(lo0, previous_force - dr);
    hi0 = std::min(hi0, previous_force + dr);
  }
  MpcSolution& sol = s.solution;
  sol.iterations = 0;
  sol.rounds = 0;
  sol.state_rows = 0;
  sol.fallback = false;
  if (lo0 > hi0) {
    // previous_force is further outside +-max_force than one step of max_force_rate: no u_0
    // meets both. Not given to Clp; the plan is the rate-limited path back into the bound.
    double u = previous_force;
    sol.force.resize(nu);
    for (std::size_t k = 0; k < nu; ++k) {
      u += std::clamp(std::clamp(u, -o.max_force, o.max_force) - u, -dr, dr);
      sol.force[k] = u;
    }
    sol.optimal = false;
    sol.status =
        "primal infeasible (previous_force out of reach of control.max_force at "
        "control.max_force_rate)";
    std::fill(s.last_ratio.begin(), s.last_ratio.end(), 0.0);
  } else {
    // Objective (scaled): 1/2 y^T Q y - (force_scale / objective_scale) g^T y.
    double* obj = s.clp.objective();
    double* col_lo = s.clp.columnLower();
    double* col_hi = s.clp.columnUpper();
    const auto scaled = [&](double v, double inf) {
      return std::isfinite(v) ? v / s.force_scale : inf;
    };
    for (std::size_t j = 0; j < nu; ++j) {
      obj[j] = -g(ix(j)) * s.force_scale / s.objective_scale;
      col_lo[j] = scaled(j == 0 ? lo0 : -o.max_force, -COIN_DBL_MAX);
      col_hi[j] = scaled(j == 0 ? hi0 : o.max_force, COIN_DBL_MAX);
    }
    const std::size_t ns = s.srow_comp.size();
    VectorXd free_scaled(ix(ns));
    for (std::size_t i = 0; i < ns; ++i) {
      free_scaled(ix(i)) = a[s.srow_step[i]](s.srow_comp[i]) / s.srow_bound[i];
    }
    s.solve_lazy(free_scaled);
  }
  const Eigen::Map<const VectorXd> u(sol.force.data(), ix(nu));
  sol.predicted_energy = g.dot(u) + u.dot(s.w.triangularView<Eigen::Lower>() * u);
  s.fill_violations(a, previous_force, sol);
  sol.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sol;
}

bool MpcController::Impl::run_clp(MpcSolution& sol, VectorXd& y) {
  // The arrays were changed in place: tell Clp that bounds and objective are new.
  clp.setWhatsChanged(0);
  if (opt.algorithm == MpcAlgorithm::primal_simplex) {
    if (reset_basis) clp.allSlackBasis(true);
    reset_basis = false;
    clp.primal();  // from the basis of the previous solve
    sol.iterations += clp.numberIterations();
    if (!clp.isProvenOptimal()) {
      // The primal simplex stalled (or stopped short): the barrier solves the same model, and
      // the next primal solve starts afresh (not from a basis that failed).
      sol.fallback = true;
      reset_basis = true;
      clp.setWhatsChanged(0);
      clp.barrier(false);
      sol.iterations += clp.numberIterations();
    }
  } else {
    clp.barrier(false);  // no crossover: the interior solution, to the barrier's tolerance
    sol.iterations += clp.numberIterations();
  }
  ++sol.rounds;
  const double* yy = clp.primalColumnSolution();
  y = Eigen::Map<const VectorXd>(yy, ix(steps));
  return clp.isProvenOptimal();
}

void MpcController::Impl::solve_lazy(const VectorXd& free_scaled) {
  MpcSolution& sol = solution;
  const std::size_t ns = srow_comp.size();
  // The working set: every row (lazy_state_rows off), or the rows that were active or nearly
  // active along the previous plan, shifted by one step (row k now is row k + 1 then).
  std::vector<char> want(ns, opt.lazy_state_rows ? 0 : 1);
  if (opt.lazy_state_rows) {
    for (std::size_t i = 0; i < ns; ++i) {
      if (srow_step[i] < steps && last_ratio[i + 1] >= 1.0 - kNearlyActive) want[i] = 1;
    }
  }
  VectorXd y, ratio;
  bool optimal = false;
  for (;;) {
    set_state_rows(want, free_scaled);
    optimal = run_clp(sol, y);
    ratio = (free_scaled + srow_coef * y).cwiseAbs();
    if (!optimal) break;
    bool added = false;
    for (std::size_t i = 0; i < ns; ++i) {
      if (want[i] == 0 && ratio(ix(i)) > 1.0 + kRowTolerance) {
        want[i] = 1;
        added = true;
      }
    }
    if (!added) break;
    if (sol.rounds >= kMaxLazyRounds) std::fill(want.begin(), want.end(), 1);
  }
  for (std::size_t i = 0; i < ns; ++i) last_ratio[i] = ratio(ix(i));
  sol.state_rows = static_cast<std::size_t>(std::count(want.begin(), want.end(), 1));
  sol.optimal = optimal;
  const int st = clp.status();
  switch (st) {
    case 0:
      sol.status = optimal ? "optimal" : "not proven optimal";
      break;
    case 1:
      sol.status = "primal infeasible";
      break;
    case 2:
      sol.status = "dual infeasible (unbounded)";
      break;
    case 3:
      sol.status = "iteration limit";
      break;
    default:
      sol.status = "Clp error (status " + std::to_string(st) + ", secondary " +
                   std::to_string(clp.secondaryStatus()) + ")";
      break;
  }
  sol.force.resize(steps);
  for (std::size_t j = 0; j < steps; ++j) sol.force[j] = y(ix(j)) * force_scale;
  if (!optimal && opt.algorithm == MpcAlgorithm::primal_simplex) reset_basis = true;
}

std::vector<double> MpcController::predict(std::span<const double> state,
                                           std::span<const double> excitation,
                                           std::span<const double> force) const {
  const Impl& s = *impl_;
  s.check_inputs(state, excitation, 0.0);
  if (force.size() != s.steps) throw std::invalid_argument("MPC predict: force needs N values");
  std::vector<double> out;
  out.reserve((s.steps + 1) * s.n);
  VectorXd x = Eigen::Map<const VectorXd>(state.data(), ix(s.n));
  out.insert(out.end(), x.data(), x.data() + x.size());
  for (std::size_t k = 0; k < s.steps; ++k) {
    x = s.phi * x + s.gu * force[k] + s.gf0 * excitation[k] + s.gf1 * excitation[k + 1];
    out.insert(out.end(), x.data(), x.data() + x.size());
  }
  return out;
}

}  // namespace wavebuoy::control
