// The MPC of the linear PTO force (docs/model.md §17.4) on WEC-Sim's MPC case, the OES sphere of
// tests/data/bem/sphere.out: the discrete model and its energy against a fine RK4 integration of
// the continuous model, the constraints, the power against the frequency-domain optimum and the
// best passive damper, and the refusal of bad options.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "common/sphere_mpc.hpp"
#include "wavebuoy/control/mpc.hpp"
#include "wavebuoy/errors.hpp"

namespace wavebuoy {
namespace {

using control::MpcController;
using control::MpcModel;
using control::MpcOptions;

const testing::SphereMpcCase& sphere() {
  static const testing::SphereMpcCase c = testing::sphere_mpc_case(WAVEBUOY_TEST_DATA_DIR);
  return c;
}

// The continuous model, x = (zeta, zeta', r...), with the absorbed energy as a last state.
void derivative(const MpcModel& m, const std::vector<double>& x, double u, double f,
                std::vector<double>& dx) {
  const std::size_t n = x.size() - 1;
  dx.assign(x.size(), 0.0);
  dx[0] = x[1];
  dx[1] = (-m.stiffness * x[0] - m.radiation.force(x.data() + 2) + f - u) / m.mass;
  m.radiation.derivative(x.data() + 2, x[1], dx.data() + 2);
  dx[n] = u * x[1];
}

// RK4 over [t0, t0 + dt] with `sub` steps, u held, F_e = excitation(t).
void rk4(const MpcModel& m, std::vector<double>& x, double t0, double dt, int sub, double u,
         const std::function<double(double)>& excitation) {
  const double h = dt / sub;
  std::vector<double> k1, k2, k3, k4, y(x.size());
  for (int i = 0; i < sub; ++i) {
    const double t = t0 + i * h;
    const auto stage = [&](const std::vector<double>& k, double c) {
      for (std::size_t j = 0; j < x.size(); ++j) y[j] = x[j] + c * h * k[j];
    };
    derivative(m, x, u, excitation(t), k1);
    stage(k1, 0.5);
    derivative(m, y, u, excitation(t + 0.5 * h), k2);
    stage(k2, 0.5);
    derivative(m, y, u, excitation(t + 0.5 * h), k3);
    stage(k3, 1.0);
    derivative(m, y, u, excitation(t + h), k4);
    for (std::size_t j = 0; j < x.size(); ++j) {
      x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
  }
}

// The excitation as the MPC sees it between its samples (first-order hold).
std::function<double(double)> foh(const std::vector<double>& f, double dt) {
  return [f, dt](double t) {
    const double s = t / dt;
    const auto k = std::min(static_cast<std::size_t>(std::max(0.0, std::floor(s))), f.size() - 2);
    const double a = s - static_cast<double>(k);
    return f[k] + a * (f[k + 1] - f[k]);
  };
}

std::vector<double> samples(const std::function<double(double)>& h, double t0, double dt,
                            std::size_t n) {
  std::vector<double> f(n);
  for (std::size_t k = 0; k < n; ++k) f[k] = h(t0 + static_cast<double>(k) * dt);
  return f;
}

TEST(Mpc, DiscreteModelAndEnergyMatchFineRk4) {
  const auto& c = sphere();
  MpcOptions o;  // dt 0.5, horizon 15 s, no bounds
  const MpcController mpc(c.model, o);
  ASSERT_EQ(mpc.steps(), 30u);
  ASSERT_EQ(mpc.state_size(), 2 + c.model.radiation.order());
  const auto sea = testing::jonswap_excitation(c.db, 2.5, 8.0, 60, 7);
  const std::vector<double> f = samples(sea, 0.0, o.dt, mpc.steps() + 1);
  std::vector<double> x(mpc.state_size(), 0.0);
  x[0] = 0.3;
  x[1] = -0.2;
  std::vector<double> y = x;
  y.push_back(0.0);  // energy
  double energy = 0.0, scale_x = 0.0, scale_v = 0.0;
  for (std::size_t k = 0; k < mpc.steps(); ++k) {
    const double u = 8e5 * std::sin(0.7 * static_cast<double>(k)) + 1e5;
    energy += mpc.step_energy(x, u, f[k], f[k + 1]);
    x = mpc.step(x, u, f[k], f[k + 1]);
    const auto fk = [&](double s) { return f[k] + (f[k + 1] - f[k]) * s / o.dt; };
    rk4(c.model, y, 0.0, o.dt, 400, u, fk);
    scale_x = std::max(scale_x, std::abs(y[0]));
    scale_v = std::max(scale_v, std::abs(y[1]));
  }
  std::printf("after 30 steps: zeta %.9f (RK4 %.9f), zeta' %.9f (RK4 %.9f), E %.6e J (RK4 %.6e)\n",
              x[0], y[0], x[1], y[1], energy, y.back());
  EXPECT_NEAR(x[0], y[0], 1e-9 * scale_x);
  EXPECT_NEAR(x[1], y[1], 1e-9 * scale_v);
  for (std::size_t j = 2; j < mpc.state_size(); ++j) EXPECT_NEAR(x[j], y[j], 1e-9 * scale_x) << j;
  EXPECT_NEAR(energy, y.back(), 1e-8 * std::abs(y.back()));
}

// The first-order hold against the smooth excitation itself: the state after 15 s differs by
// what the hold misses of F_e between samples (stated in docs/model.md §17.4).
TEST(Mpc, FirstOrderHoldErrorAgainstTheSmoothExcitation) {
  const auto& c = sphere();
  MpcOptions o;
  const MpcController mpc(c.model, o);
  const auto sea = testing::jonswap_excitation(c.db, 2.5, 8.0, 60, 11);
  const std::vector<double> f = samples(sea, 0.0, o.dt, mpc.steps() + 1);
  std::vector<double> x(mpc.state_size(), 0.0), y(mpc.state_size() + 1, 0.0);
  double vmax = 0.0, err = 0.0;
  for (std::size_t k = 0; k < mpc.steps(); ++k) {
    x = mpc.step(x, 0.0, f[k], f[k + 1]);
    rk4(c.model, y, static_cast<double>(k) * o.dt, o.dt, 200, 0.0, sea);
    vmax = std::max(vmax, std::abs(y[1]));
    err = std::max(err, std::abs(x[1] - y[1]));
  }
  std::printf(
      "FOH of F_e at dt 0.5 s, JONSWAP Hs 2.5 m Tp 8 s: max |dzeta'| %.3e of max %.3f "
      "m/s (%.2f %%)\n",
      err, vmax, 100.0 * err / vmax);
  EXPECT_LT(err, 0.03 * vmax);
}

struct LoopResult {
  double power = 0.0;  // mean absorbed power over the window [W]
  double max_force = 0.0, max_rate = 0.0, max_z = 0.0, max_v = 0.0;
  double max_violation = 0.0;
  int failures = 0;
};

// Receding horizon on the continuous plant (RK4, 50 sub-steps per control step): u_0 of each
// solve held over dt; the mean absorbed power over [t_avg, t_end]. With `sampled`, the plant's
// excitation is the first-order hold of fe's samples, as the MPC predicts it (no model error).
LoopResult closed_loop(const MpcModel& m, const MpcOptions& o,
                       const std::function<double(double)>& fe_smooth, double t_end, double t_avg,
                       bool sampled = false) {
  std::function<double(double)> fe = fe_smooth;
  if (sampled) {
    const auto n = static_cast<std::size_t>((t_end + o.horizon) / o.dt) + 3;
    fe = foh(samples(fe_smooth, 0.0, o.dt, n), o.dt);
  }
  MpcController mpc(m, o);
  const std::size_t n = mpc.state_size(), ticks = static_cast<std::size_t>(t_end / o.dt + 0.5);
  std::vector<double> y(n + 1, 0.0), f(mpc.steps() + 1);
  LoopResult r;
  double prev = 0.0, e_avg = 0.0;
  for (std::size_t i = 0; i < ticks; ++i) {
    const double t = static_cast<double>(i) * o.dt;
    for (std::size_t k = 0; k <= mpc.steps(); ++k) f[k] = fe(t + static_cast<double>(k) * o.dt);
    const auto& s = mpc.solve(std::span<const double>(y.data(), n), f, prev);
    if (!s.optimal && r.failures++ < 3) {
      std::printf("t %.2f: %s after %d iterations\n", t, s.status.c_str(), s.iterations);
    }
    r.max_violation = std::max(r.max_violation, s.max_violation);
    const double u = s.force[0];
    r.max_force = std::max(r.max_force, std::abs(u));
    r.max_rate = std::max(r.max_rate, std::abs(u - prev) / o.dt);
    prev = u;
    const double e0 = y[n];
    rk4(m, y, t, o.dt, 50, u, fe);
    if (t >= t_avg - 1e-9) e_avg += y[n] - e0;
    r.max_z = std::max(r.max_z, std::abs(y[0]));
    r.max_v = std::max(r.max_v, std::abs(y[1]));
  }
  r.power = e_avg / (t_end - t_avg);
  return r;
}

// The intrinsic impedance of the MPC's model: Z_i = B + i (omega (m + A) - C / omega).
std::complex<double> impedance(const MpcModel& m, double w) {
  return m.radiation.transfer(w) + std::complex<double>(0.0, w * m.mass - m.stiffness / w);
}

TEST(Mpc, RegularWavePowerAgainstOptimalAndPassiveControl) {
  const auto& c = sphere();
  const double period = 8.0, w = 2.0 * std::numbers::pi / period, a = 1.0;
  const std::complex<double> x = c.db.excitation_at(HeaveDatabase::Excitation::total, w);
  const double fa = a * std::abs(x), ph = std::arg(x);
  const auto fe = [=](double t) { return fa * std::cos(w * t + ph); };
  const std::complex<double> z = impedance(c.model, w);
  const double b = z.real();
  const double p_opt = fa * fa / (8.0 * b);
  const double cp = std::abs(z);
  const double v_passive = fa / std::abs(z + cp);
  const double p_passive = 0.5 * cp * v_passive * v_passive;
  const double force_passive = cp * v_passive;
  // Loose bounds (none), a 30 s horizon, 0.25 s steps; 20 periods, averaged over the last 10.
  MpcOptions loose;
  loose.dt = 0.25;
  loose.horizon = 30.0;
  const LoopResult r = closed_loop(c.model, loose, fe, 20 * period, 10 * period);
  std::printf(
      "T 8 s, a 1 m: optimal 1/8 |F|^2/B = %.1f kW, MPC %.1f kW (%.2f %%), best passive "
      "(c = |Z_i| = %.4g N s/m) %.1f kW; MPC max |u| %.3g N, |zeta| %.2f m\n",
      p_opt / 1e3, r.power / 1e3, 100.0 * (r.power / p_opt - 1.0), cp, p_passive / 1e3, r.max_force,
      r.max_z);
  EXPECT_EQ(r.failures, 0);
  EXPECT_NEAR(r.power, p_opt, 0.03 * p_opt);
  // A force bound at the passive damper's force amplitude: the damper is feasible, reactive
  // control is not.
  MpcOptions tight = loose;
  tight.max_force = force_passive;
  const LoopResult rt = closed_loop(c.model, tight, fe, 20 * period, 10 * period);
  std::printf(
      "max_force %.4g N (the passive damper's amplitude): MPC %.1f kW, passive %.1f kW, "
      "optimal %.1f kW\n",
      force_passive, rt.power / 1e3, p_passive / 1e3, p_opt / 1e3);
  EXPECT_EQ(rt.failures, 0);
  EXPECT_LE(rt.max_force, force_passive * (1.0 + 1e-6));
  EXPECT_LT(rt.power, 0.9 * r.power);
  EXPECT_GE(rt.power, p_passive);
}

// Each kind of bound active in some solve of the WEC-Sim case (JONSWAP Hs 2.5 m Tp 8 s), and
// every bound held in every prediction to 1e-6 of the bound.
TEST(Mpc, ConstraintsHoldAndAreActive) {
  const auto& c = sphere();
  const auto sea = testing::jonswap_excitation(c.db, 2.5, 8.0, 80, 3);
  struct Case {
    const char* name;
    MpcOptions o;
  };
  std::vector<Case> cases;
  MpcOptions base = testing::wecsim_mpc_options();
  cases.push_back({"WEC-Sim", base});
  MpcOptions o = base;
  o.max_force = 3e5;
  cases.push_back({"force 3e5 N", o});
  o = base;
  o.max_force_rate = 2e5;
  cases.push_back({"rate 2e5 N/s", o});
  o = base;
  o.max_position = 0.5;
  cases.push_back({"position 0.5 m", o});
  o = base;
  o.max_velocity = 0.4;
  cases.push_back({"velocity 0.4 m/s", o});
  std::vector<LoopResult> runs;
  for (const Case& cs : cases) {
    runs.push_back(closed_loop(c.model, cs.o, sea, 100.0, 20.0, true));
    const LoopResult& r = runs.back();
    std::printf(
        "%-18s P %.1f kW, max |u| %.4g N, rate %.4g N/s, |zeta| %.3f m, |zeta'| %.3f m/s, "
        "max predicted violation %.2e, failures %d\n",
        cs.name, r.power / 1e3, r.max_force, r.max_rate, r.max_z, r.max_v, r.max_violation,
        r.failures);
    EXPECT_EQ(r.failures, 0) << cs.name;
    EXPECT_LE(r.max_violation, 1e-6) << cs.name;
    EXPECT_LE(r.max_force, cs.o.max_force * (1 + 1e-6)) << cs.name;
    EXPECT_LE(r.max_rate, cs.o.max_force_rate * (1 + 1e-6)) << cs.name;
    // The plant is the model the MPC predicts with (to RK4's error): the state bounds hold at
    // the control instants to the solver's tolerance.
    EXPECT_LE(r.max_z, cs.o.max_position * (1 + 1e-6)) << cs.name;
    EXPECT_LE(r.max_v, cs.o.max_velocity * (1 + 1e-6)) << cs.name;
  }
  // Active: the tightened bound is reached (within 2 %) in its case.
  EXPECT_GE(runs[1].max_force, 0.98 * cases[1].o.max_force);
  EXPECT_GE(runs[2].max_rate, 0.98 * cases[2].o.max_force_rate);
  EXPECT_GE(runs[3].max_z, 0.98 * cases[3].o.max_position);
  EXPECT_GE(runs[4].max_v, 0.98 * cases[4].o.max_velocity);
}

TEST(Mpc, PredictedEnergyIsTheEnergyOfTheSimulatedForces) {
  const auto& c = sphere();
  MpcOptions o = testing::wecsim_mpc_options();
  MpcController mpc(c.model, o);
  const auto sea = testing::jonswap_excitation(c.db, 2.5, 8.0, 60, 5);
  const std::vector<double> f = samples(sea, 40.0, o.dt, mpc.steps() + 1);
  std::vector<double> x(mpc.state_size(), 0.0);
  x[0] = 0.5;
  x[1] = 0.8;
  const auto& s = mpc.solve(x, f, 0.0);
  ASSERT_TRUE(s.optimal) << s.status;
  std::vector<double> y = x;
  y.push_back(0.0);
  const auto fh = foh(f, o.dt);
  for (std::size_t k = 0; k < mpc.steps(); ++k) {
    rk4(c.model, y, static_cast<double>(k) * o.dt, o.dt, 200, s.force[k], fh);
  }
  std::printf("predicted %.6e J, RK4 of the same forces %.6e J, %d iterations, %.3f ms\n",
              s.predicted_energy, y.back(), s.iterations, 1e3 * s.solve_seconds);
  EXPECT_GT(s.predicted_energy, 0.0);
  EXPECT_NEAR(s.predicted_energy, y.back(), 1e-7 * std::abs(y.back()));
  // The QP in physical units is consistent with the reported energy.
  const control::MpcQp qp = mpc.build_qp(x, f, 0.0);
  double e = qp.energy_constant;
  for (std::size_t i = 0; i < qp.n; ++i) {
    e += qp.energy_linear[i] * s.force[i];
    for (std::size_t j = 0; j < qp.n; ++j) {
      e += s.force[i] * qp.energy_quadratic[i * qp.n + j] * s.force[j];
    }
  }
  EXPECT_NEAR(e, s.predicted_energy, 1e-9 * std::abs(e));
  // The unregularised Hessian is positive semi-definite up to rounding (passive body).
  std::printf("min eigenvalue / max of -(W + W^T): %.3e\n", mpc.hessian_min_eigenvalue_relative());
  EXPECT_GT(mpc.hessian_min_eigenvalue_relative(), -1e-9);
}

TEST(Mpc, InfeasibleSolveIsReportedNotThrown) {
  const auto& c = sphere();
  MpcOptions o = testing::wecsim_mpc_options();
  o.max_position = 0.1;
  MpcController mpc(c.model, o);
  std::vector<double> x(mpc.state_size(), 0.0);
  x[1] = 3.0;  // 3 m/s at zeta = 0: cannot stop within 0.1 m with 2e6 N at 1.5e6 N/s
  const std::vector<double> f(mpc.steps() + 1, 0.0);
  const auto& s = mpc.solve(x, f, 0.0);
  // Clp's barrier does not certify infeasibility: it stops at its iteration limit.
  EXPECT_FALSE(s.optimal);
  EXPECT_TRUE(s.status == "primal infeasible" || s.status == "iteration limit") << s.status;
  EXPECT_GT(s.max_violation, 0.0);
  EXPECT_EQ(s.force.size(), mpc.steps());
  // The controller recovers on a feasible problem.
  x[1] = 0.0;
  const auto& s2 = mpc.solve(x, f, 0.0);
  EXPECT_TRUE(s2.optimal) << s2.status;
  // A previous force beyond max_force by more than one step of the rate: no u_0 exists; the plan
  // is the rate-limited path back into the bound.
  const auto& s3 = mpc.solve(x, f, 5e6);
  EXPECT_FALSE(s3.optimal);
  EXPECT_EQ(s3.status.rfind("primal infeasible", 0), 0u) << s3.status;
  EXPECT_DOUBLE_EQ(s3.force[0], 5e6 - 1.5e6 * 0.5);
  EXPECT_DOUBLE_EQ(s3.force[1], 5e6 - 2 * 1.5e6 * 0.5);
  EXPECT_DOUBLE_EQ(s3.force[4], 2e6);
  EXPECT_DOUBLE_EQ(s3.violations.force, 5e6 - 7.5e5 - 2e6);
  // Within reach (2.5e6 N - 7.5e5 N < 2e6 N), the problem goes to Clp.
  EXPECT_EQ(mpc.solve(x, f, 2.5e6).status.find("out of reach"), std::string::npos);
}

// Clp's barrier and its warm-started primal simplex agree, on a first solve and on the next one
// (the primal simplex from the previous basis).
TEST(Mpc, BarrierAndPrimalSimplexAgree) {
  const auto& c = sphere();
  const auto sea = testing::jonswap_excitation(c.db, 2.5, 8.0, 60, 9);
  MpcOptions o = testing::wecsim_mpc_options();
  o.max_force = 5e5;
  std::vector<double> x(2 + c.model.radiation.order(), 0.0);
  x[0] = 0.4;
  x[1] = -0.6;
  std::vector<std::vector<double>> forces;
  for (const auto algo : {control::MpcAlgorithm::barrier, control::MpcAlgorithm::primal_simplex}) {
    o.algorithm = algo;
    MpcController mpc(c.model, o);
    for (const double t0 : {10.0, 10.5}) {
      const std::vector<double> f = samples(sea, t0, o.dt, mpc.steps() + 1);
      const auto& s = mpc.solve(x, f, 1e5);
      ASSERT_TRUE(s.optimal) << s.status;
      forces.push_back(s.force);
    }
  }
  for (std::size_t k = 0; k < forces[0].size(); ++k) {
    EXPECT_NEAR(forces[2][k], forces[0][k], 1e-4 * o.max_force) << k;
    EXPECT_NEAR(forces[3][k], forces[1][k], 1e-4 * o.max_force) << k;
  }
}

// The lazy state rows (MpcOptions::lazy_state_rows, docs/model.md §17.4) against the full QP
// (every row at every solve) at the same states, along a closed loop on the discrete model driven
// by the full QP's barrier plan, in cases where the position and velocity bounds are active.
// The full QP's own solver tolerance is the difference between its barrier and primal simplex
// solutions (measured: objective 1.3e-6 relative, force 1.2e-2 of max_force: the QP is flat along
// some force patterns). The lazy plan's objective is within 2e-6 of the better of the two by the
// barrier, 2e-5 by the primal simplex (which stops up to 1e-5 short after some warm starts, as
// it does on the full QP), and every row of the full QP holds.
TEST(Mpc, LazyStateRowsGiveTheFullQpsOptimum) {
  const auto& c = sphere();
  const auto sea = testing::jonswap_excitation(c.db, 2.5, 8.0, 80, 3);
  struct Case {
    const char* name;
    MpcOptions o;
  };
  std::vector<Case> cases;
  const MpcOptions base = testing::wecsim_mpc_options();
  cases.push_back({"WEC-Sim", base});
  MpcOptions o = base;
  o.max_position = 0.5;
  cases.push_back({"position 0.5 m", o});
  o = base;
  o.max_velocity = 0.4;
  cases.push_back({"velocity 0.4 m/s", o});
  o = base;
  o.max_position = 0.8;
  o.max_velocity = 0.6;
  cases.push_back({"position 0.8, velocity 0.6", o});
  using control::MpcAlgorithm;
  for (const Case& cs : cases) {
    for (const auto algo : {MpcAlgorithm::barrier, MpcAlgorithm::primal_simplex}) {
      MpcOptions full_b = cs.o, full_p = cs.o, lazy_o = cs.o;
      full_b.lazy_state_rows = full_p.lazy_state_rows = false;
      full_b.algorithm = MpcAlgorithm::barrier;
      full_p.algorithm = MpcAlgorithm::primal_simplex;
      lazy_o.algorithm = algo;
      MpcController fb(c.model, full_b), fp(c.model, full_p), lazy(c.model, lazy_o);
      std::vector<double> x(fb.state_size(), 0.0), f(fb.steps() + 1);
      double prev = 0.0, max_du = 0.0, max_dj = 0.0, ref_du = 0.0, ref_dj = 0.0, max_viol = 0.0;
      std::size_t resolved = 0, with_rows = 0, state_rows = 0, fallbacks = 0, failures = 0;
      const std::size_t ticks = 200;
      for (std::size_t i = 0; i < ticks; ++i) {
        const double t = static_cast<double>(i) * cs.o.dt;
        for (std::size_t k = 0; k < f.size(); ++k) f[k] = sea(t + static_cast<double>(k) * cs.o.dt);
        const control::MpcSolution sb = fb.solve(x, f, prev);
        const control::MpcSolution sp = fp.solve(x, f, prev);
        const control::MpcSolution& sl = lazy.solve(x, f, prev);
        failures += (sb.optimal && sp.optimal && sl.optimal) ? 0 : 1;
        EXPECT_EQ(sb.state_rows, 2 * fb.steps());
        resolved += sl.rounds > 1 ? 1 : 0;
        with_rows += sl.state_rows > 0 ? 1 : 0;
        state_rows += sl.state_rows;
        fallbacks += sl.fallback ? 1 : 0;
        // The full QP's objective 1/2 u^T H u + c^T u at the three plans.
        const control::MpcQp qp = fb.build_qp(x, f, prev);
        const auto objective = [&](const std::vector<double>& u) {
          double v = 0.0;
          for (std::size_t a = 0; a < qp.n; ++a) {
            double hu = 0.0;
            for (std::size_t b = 0; b < qp.n; ++b) hu += qp.hessian[a * qp.n + b] * u[b];
            v += 0.5 * u[a] * hu + qp.linear[a] * u[a];
          }
          return v;
        };
        const double jb = objective(sb.force), jp = objective(sp.force), jl = objective(sl.force);
        const double best = std::min(jb, jp);
        ref_dj = std::max(ref_dj, std::abs(jp - jb) / std::abs(best));
        max_dj = std::max(max_dj, std::abs(jl - best) / std::abs(best));
        const auto& near = jb <= jp ? sb.force : sp.force;
        for (std::size_t k = 0; k < near.size(); ++k) {
          ref_du = std::max(ref_du, std::abs(sp.force[k] - sb.force[k]) / cs.o.max_force);
          max_du = std::max(max_du, std::abs(sl.force[k] - near[k]) / cs.o.max_force);
        }
        max_viol = std::max(max_viol, sl.max_violation);
        x = fb.step(x, sb.force[0], f[0], f[1]);
        prev = sb.force[0];
      }
      const bool barrier = algo == MpcAlgorithm::barrier;
      std::printf(
          "%-26s %-7s lazy: |dJ|/|J| %.1e, |du| %.1e of max_force (full QP, barrier vs primal: "
          "%.1e, %.1e); max violation %.1e; state rows in %zu of %zu solves (mean %.1f of %zu), "
          "%zu re-solved, %zu fallbacks\n",
          cs.name, barrier ? "barrier" : "primal", max_dj, max_du, ref_dj, ref_du, max_viol,
          with_rows, ticks, static_cast<double>(state_rows) / static_cast<double>(ticks),
          2 * fb.steps(), resolved, fallbacks);
      EXPECT_EQ(failures, 0u) << cs.name;
      EXPECT_LE(max_dj, barrier ? 2e-6 : 2e-5) << cs.name;
      EXPECT_LE(max_du, 2e-2) << cs.name;
      EXPECT_LE(max_viol, 1e-6) << cs.name;
      EXPECT_GT(with_rows, 0u) << cs.name;
      EXPECT_LT(state_rows, ticks * fb.steps()) << cs.name;  // fewer than half the rows
      if (cs.o.max_position < 4.0 || cs.o.max_velocity < 3.0) {
        EXPECT_GT(resolved, 0u) << cs.name;
      }
    }
  }
}

// The primal simplex stalls on a 120-step horizon with a force bound active over much of it (the
// tight case of RegularWavePowerAgainstOptimalAndPassiveControl, where it stopped at its
// iteration limit in 302 of 800 solves before the fallback): the barrier takes over, and every
// solve ends optimal with the barrier controller's plan.
TEST(Mpc, PrimalSimplexFallsBackToTheBarrier) {
  const auto& c = sphere();
  const double period = 8.0, w = 2.0 * std::numbers::pi / period;
  const std::complex<double> xw = c.db.excitation_at(HeaveDatabase::Excitation::total, w);
  const double fa = std::abs(xw), ph = std::arg(xw);
  MpcOptions o;
  o.dt = 0.25;
  o.horizon = 30.0;
  o.max_force = 3.452e5;
  MpcOptions p = o;
  p.algorithm = control::MpcAlgorithm::primal_simplex;
  MpcController barrier(c.model, o), primal(c.model, p);
  std::vector<double> x(barrier.state_size(), 0.0), f(barrier.steps() + 1);
  double prev = 0.0, max_du = 0.0;
  std::size_t fallbacks = 0, failures = 0;
  for (std::size_t i = 0; i < 160; ++i) {
    const double t = static_cast<double>(i) * o.dt;
    for (std::size_t k = 0; k < f.size(); ++k) {
      f[k] = fa * std::cos(w * (t + static_cast<double>(k) * o.dt) + ph);
    }
    const control::MpcSolution sb = barrier.solve(x, f, prev);
    const control::MpcSolution& sp = primal.solve(x, f, prev);
    failures += (sb.optimal && sp.optimal) ? 0 : 1;
    fallbacks += sp.fallback ? 1 : 0;
    for (std::size_t k = 0; k < sb.force.size(); ++k) {
      max_du = std::max(max_du, std::abs(sp.force[k] - sb.force[k]) / o.max_force);
    }
    x = barrier.step(x, sb.force[0], f[0], f[1]);
    prev = sb.force[0];
  }
  std::printf("120 steps, max_force 3.452e5 N: %zu of 160 primal solves fell back, max |du| %.2e\n",
              fallbacks, max_du);
  EXPECT_EQ(failures, 0u);
  EXPECT_GT(fallbacks, 0u);  // the case still makes the primal simplex stall
  EXPECT_LE(max_du, 1e-3);   // measured 1.9e-4
}

TEST(Mpc, BadOptionsNameTheirKey) {
  const auto& c = sphere();
  const auto key_of = [&](const MpcOptions& o, const MpcModel& m) -> std::string {
    try {
      MpcController mpc(m, o);
    } catch (const ConfigError& e) {
      return e.key();
    }
    return "";
  };
  const MpcOptions ok;
  const auto with = [&](auto set) {
    MpcOptions o = ok;
    set(o);
    return key_of(o, c.model);
  };
  EXPECT_EQ(with([](MpcOptions& o) { o.dt = 0.0; }), "control.mpc_dt");
  EXPECT_EQ(with([](MpcOptions& o) { o.dt = -0.5; }), "control.mpc_dt");
  EXPECT_EQ(with([](MpcOptions& o) { o.dt = std::nan(""); }), "control.mpc_dt");
  EXPECT_EQ(with([](MpcOptions& o) { o.horizon = 0.2; }), "control.horizon");
  EXPECT_EQ(with([](MpcOptions& o) { o.max_force = -1.0; }), "control.max_force");
  EXPECT_EQ(with([](MpcOptions& o) { o.max_force_rate = -1.0; }), "control.max_force_rate");
  EXPECT_EQ(with([](MpcOptions& o) { o.max_position = -1.0; }), "control.max_position");
  EXPECT_EQ(with([](MpcOptions& o) { o.max_velocity = 0.0; }), "control.max_velocity");
  EXPECT_EQ(with([](MpcOptions& o) { o.max_force = 1e6; }), "");
  // The library options have no configuration key: std::invalid_argument naming the field.
  const auto library_error = [&](auto set) -> std::string {
    MpcOptions o = ok;
    set(o);
    try {
      MpcController mpc(c.model, o);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(library_error([](MpcOptions& o) {
              o.regularisation = 0.0;
            }).rfind("MpcOptions::regularisation must be", 0),
            0u);
  EXPECT_EQ(library_error([](MpcOptions& o) {
              o.max_iterations = 0;
            }).rfind("MpcOptions::max_iterations must be", 0),
            0u);
  EXPECT_EQ(library_error([](MpcOptions& o) {
              o.algorithm = static_cast<control::MpcAlgorithm>(7);
            }).rfind("MpcOptions::algorithm", 0),
            0u);
  MpcModel m = c.model;
  m.stiffness = -1.0;
  EXPECT_EQ(key_of(ok, m), "pto.stiffness");
}

}  // namespace
}  // namespace wavebuoy
