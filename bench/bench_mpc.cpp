// Speed of the MPC solve (docs/performance.md, "Control: MPC solve"; docs/dependencies.md, "The
// MPC's QP solver") on WEC-Sim's MPC case: the OES sphere of tests/data/bem/sphere.out, a 15 s
// horizon in 0.5 s steps (N = 30), force 2e6 N, rate 1.5e6 N/s, position 4 m, velocity 3 m/s,
// JONSWAP Hs 2.5 m Tp 8 s (seeded phases). 400 s of control = 800 solves in closed loop, the
// plant being the MPC's own discrete model.
//   BM_MpcRun/<algorithm>        the 800 solves of 400 s of control (Time: per 800 solves;
//                                 time_per_solve), by Clp (the library's MpcController), with the
//                                 lazy state rows (the default) or _all_rows (every row, every
//                                 solve); tight_*: position 0.8 m, velocity 0.6 m/s
//   BM_MpcQp/<solver>            the same 800 QPs (from the Clp barrier run) solved by another
//                                 solver, warm-started from the previous solution shifted by one
//                                 step: NLopt SLSQP, Ipopt and ALGLIB (when built with them)
//   build/bench/bench_mpc --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <string>
#include <vector>

#include "common/sphere_mpc.hpp"
#include "wavebuoy/control/mpc.hpp"

#ifdef WAVEBUOY_BENCH_IPOPT
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#endif
#ifdef WAVEBUOY_BENCH_ALGLIB
#include <libalglib/optimization.h>
#endif

namespace {

using wavebuoy::control::MpcAlgorithm;
using wavebuoy::control::MpcController;
using wavebuoy::control::MpcQp;

constexpr std::size_t kSolves = 800;

const wavebuoy::testing::SphereMpcCase& sphere() {
  static const auto c = wavebuoy::testing::sphere_mpc_case(WAVEBUOY_TEST_DATA_DIR);
  return c;
}

struct LoopStats {
  std::size_t failures = 0;
  double energy = 0.0;  // absorbed over the 400 s [J]
  int iterations = 0;
  int rounds = 0, max_rounds = 0;
  std::size_t state_rows = 0, fallbacks = 0;
  double max_solve_seconds = 0.0;
};

// 400 s of receding-horizon control; `qps` collects the QPs when given.
LoopStats control_loop(MpcController& mpc, std::vector<MpcQp>* qps = nullptr) {
  const auto& c = sphere();
  static const auto sea = wavebuoy::testing::jonswap_excitation(c.db, 2.5, 8.0, 80, 3);
  const double dt = mpc.options().dt;
  std::vector<double> x(mpc.state_size(), 0.0), f(mpc.steps() + 1);
  LoopStats st;
  double prev = 0.0;
  for (std::size_t i = 0; i < kSolves; ++i) {
    const double t = static_cast<double>(i) * dt;
    for (std::size_t k = 0; k <= mpc.steps(); ++k) f[k] = sea(t + static_cast<double>(k) * dt);
    if (qps != nullptr) qps->push_back(mpc.build_qp(x, f, prev));
    const auto& s = mpc.solve(x, f, prev);
    st.failures += s.optimal ? 0 : 1;
    st.iterations += s.iterations;
    st.rounds += s.rounds;
    st.max_rounds = std::max(st.max_rounds, s.rounds);
    st.max_solve_seconds = std::max(st.max_solve_seconds, s.solve_seconds);
    st.state_rows += s.state_rows;
    st.fallbacks += s.fallback ? 1 : 0;
    st.energy += mpc.step_energy(x, s.force[0], f[0], f[1]);
    x = mpc.step(x, s.force[0], f[0], f[1]);
    prev = s.force[0];
  }
  return st;
}

// WEC-Sim's bounds, or with `tight` position 0.8 m and velocity 0.6 m/s (state rows active in
// every solve).
MpcController controller(MpcAlgorithm algorithm, bool lazy = true, bool tight = false) {
  auto o = wavebuoy::testing::wecsim_mpc_options();
  o.algorithm = algorithm;
  o.lazy_state_rows = lazy;
  if (tight) {
    o.max_position = 0.8;
    o.max_velocity = 0.6;
  }
  return {sphere().model, o};
}

void report(benchmark::State& state, const LoopStats& st) {
  state.counters["failures"] = static_cast<double>(st.failures);
  state.counters["iterations_per_solve"] = st.iterations / static_cast<double>(kSolves);
  state.counters["rounds_per_solve"] = st.rounds / static_cast<double>(kSolves);
  state.counters["state_rows_per_solve"] = static_cast<double>(st.state_rows) / kSolves;
  state.counters["max_rounds"] = st.max_rounds;
  state.counters["max_solve_ms"] = 1e3 * st.max_solve_seconds;
  state.counters["fallbacks"] = static_cast<double>(st.fallbacks);
  state.counters["mean_power_kW"] = st.energy / 400.0 / 1e3;
  state.counters["time_per_solve"] = benchmark::Counter(
      static_cast<double>(kSolves),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_MpcRun(benchmark::State& state, MpcAlgorithm algorithm, bool lazy, bool tight = false) {
  MpcController mpc = controller(algorithm, lazy, tight);
  LoopStats st;
  for (auto _ : state) {
    st = control_loop(mpc);
    const double e = st.energy;  // the const overload: the non-const one may clobber a double
    benchmark::DoNotOptimize(e);
  }
  report(state, st);
}

BENCHMARK_CAPTURE(BM_MpcRun, clp_primal_simplex, MpcAlgorithm::primal_simplex, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MpcRun, clp_barrier, MpcAlgorithm::barrier, true)
    ->Unit(benchmark::kMillisecond);
// Every state row at every solve (MpcOptions::lazy_state_rows = false): the formulation before.
BENCHMARK_CAPTURE(BM_MpcRun, clp_primal_simplex_all_rows, MpcAlgorithm::primal_simplex, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MpcRun, clp_barrier_all_rows, MpcAlgorithm::barrier, false)
    ->Unit(benchmark::kMillisecond);
// Position 0.8 m and velocity 0.6 m/s: many state rows active, many re-solves.
BENCHMARK_CAPTURE(BM_MpcRun, tight_clp_barrier, MpcAlgorithm::barrier, true, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MpcRun, tight_clp_primal_simplex, MpcAlgorithm::primal_simplex, true, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MpcRun, tight_clp_barrier_all_rows, MpcAlgorithm::barrier, false, true)
    ->Unit(benchmark::kMillisecond);

// ---- the same QPs, other solvers ------------------------------------------------------------

const std::vector<MpcQp>& recorded_qps() {
  static const std::vector<MpcQp> qps = [] {
    std::vector<MpcQp> q;
    MpcController mpc = controller(MpcAlgorithm::barrier, false);
    control_loop(mpc, &q);
    return q;
  }();
  return qps;
}

// The QP scaled as the library scales it for Clp: y = u / max_force, objective / (max H_jj
// max_force^2), each row / its half-width.
struct Scaled {
  std::size_t n = 0, rows = 0;
  std::vector<double> h, g, lo, hi, a, al, au;
};

Scaled scale(const MpcQp& q, double fs) {
  Scaled s;
  s.n = q.n;
  s.rows = q.rows;
  double hmax = 0.0;
  for (std::size_t j = 0; j < q.n; ++j) hmax = std::max(hmax, q.hessian[j * q.n + j]);
  const double es = hmax * fs * fs;
  for (double v : q.hessian) s.h.push_back(v * fs * fs / es);
  for (std::size_t j = 0; j < q.n; ++j) {
    s.g.push_back(q.linear[j] * fs / es);
    s.lo.push_back(q.u_lower[j] / fs);
    s.hi.push_back(q.u_upper[j] / fs);
  }
  for (std::size_t r = 0; r < q.rows; ++r) {
    const double sc = 2.0 / (q.row_upper[r] - q.row_lower[r]);
    for (std::size_t j = 0; j < q.n; ++j) s.a.push_back(q.a[r * q.n + j] * fs * sc);
    s.al.push_back(q.row_lower[r] * sc);
    s.au.push_back(q.row_upper[r] * sc);
  }
  return s;
}

std::vector<double> shifted(const std::vector<double>& y, const Scaled& s) {
  std::vector<double> y0(s.n);
  for (std::size_t j = 0; j < s.n; ++j) {
    y0[j] = std::clamp(y[std::min(j + 1, s.n - 1)], s.lo[j], s.hi[j]);
  }
  return y0;
}

double slsqp_objective(unsigned n, const double* y, double* grad, void* data) {
  const auto& s = *static_cast<const Scaled*>(data);
  double v = 0.0;
  for (unsigned i = 0; i < n; ++i) {
    double hy = 0.0;
    for (unsigned j = 0; j < n; ++j) hy += s.h[i * n + j] * y[j];
    v += 0.5 * y[i] * hy + s.g[i] * y[i];
    if (grad != nullptr) grad[i] = hy + s.g[i];
  }
  return v;
}

void slsqp_constraints(unsigned, double* result, unsigned n, const double* y, double* grad,
                       void* data) {
  const auto& s = *static_cast<const Scaled*>(data);
  for (std::size_t r = 0; r < s.rows; ++r) {
    double ay = 0.0;
    for (unsigned j = 0; j < n; ++j) ay += s.a[r * n + j] * y[j];
    result[2 * r] = ay - s.au[r];
    result[2 * r + 1] = s.al[r] - ay;
    if (grad != nullptr) {
      for (unsigned j = 0; j < n; ++j) {
        grad[(2 * r) * n + j] = s.a[r * n + j];
        grad[(2 * r + 1) * n + j] = -s.a[r * n + j];
      }
    }
  }
}

void BM_MpcQpSlsqp(benchmark::State& state) {
  const auto& qps = recorded_qps();
  const double fs = wavebuoy::testing::wecsim_mpc_options().max_force;
  std::vector<Scaled> sc;
  for (const auto& q : qps) sc.push_back(scale(q, fs));
  std::size_t failures = 0, evaluations = 0;
  for (auto _ : state) {
    failures = evaluations = 0;
    std::vector<double> y(sc.front().n, 0.0);
    for (const Scaled& s : sc) {
      nlopt::opt op(nlopt::LD_SLSQP, static_cast<unsigned>(s.n));
      op.set_lower_bounds(s.lo);
      op.set_upper_bounds(s.hi);
      op.set_min_objective(slsqp_objective, const_cast<Scaled*>(&s));
      op.add_inequality_mconstraint(slsqp_constraints, const_cast<Scaled*>(&s),
                                    std::vector<double>(2 * s.rows, 1e-8));
      op.set_xtol_rel(1e-8);
      op.set_ftol_rel(1e-12);
      op.set_maxeval(500);
      std::vector<double> y0 = shifted(y, s);
      double value = 0.0;
      nlopt::result r = nlopt::FAILURE;
      try {
        r = op.optimize(y0, value);
      } catch (const std::exception&) {
        r = nlopt::FAILURE;
      }
      failures += (r < 0 || r == nlopt::MAXEVAL_REACHED) ? 1 : 0;
      evaluations += static_cast<std::size_t>(op.get_numevals());
      y = y0;
    }
  }
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["evaluations_per_solve"] = static_cast<double>(evaluations) / kSolves;
  state.counters["time_per_solve"] = benchmark::Counter(
      static_cast<double>(kSolves),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MpcQpSlsqp)->Unit(benchmark::kMillisecond);

#ifdef WAVEBUOY_BENCH_IPOPT
// The scaled QP for Ipopt: the rows as two-sided constraints, the exact constant Hessian.
class QpNlp : public Ipopt::TNLP {
 public:
  QpNlp(const Scaled& s, std::vector<double>& y) : s_(s), y_(y) {}
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = static_cast<Ipopt::Index>(s_.n);
    m = static_cast<Ipopt::Index>(s_.rows);
    nnz_jac = n * m;
    nnz_h = n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m,
                       Ipopt::Number* gl, Ipopt::Number* gu) override {
    for (Ipopt::Index j = 0; j < n; ++j) {
      xl[j] = std::isfinite(s_.lo[j]) ? s_.lo[j] : -1e19;
      xu[j] = std::isfinite(s_.hi[j]) ? s_.hi[j] : 1e19;
    }
    for (Ipopt::Index r = 0; r < m; ++r) {
      gl[r] = s_.al[r];
      gu[r] = s_.au[r];
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool, Ipopt::Number*) override {
    const std::vector<double> y0 = shifted(y_, s_);
    std::copy(y0.begin(), y0.begin() + n, x);
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = slsqp_objective(static_cast<unsigned>(n), x, nullptr, const_cast<Scaled*>(&s_));
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    slsqp_objective(static_cast<unsigned>(n), x, g, const_cast<Scaled*>(&s_));
    return true;
  }
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m,
              Ipopt::Number* g) override {
    for (Ipopt::Index r = 0; r < m; ++r) {
      double v = 0.0;
      for (Ipopt::Index j = 0; j < n; ++j) v += s_.a[r * n + j] * x[j];
      g[r] = v;
    }
    return true;
  }
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Index m, Ipopt::Index,
                  Ipopt::Index* irow, Ipopt::Index* jcol, Ipopt::Number* values) override {
    Ipopt::Index k = 0;
    for (Ipopt::Index r = 0; r < m; ++r) {
      for (Ipopt::Index j = 0; j < n; ++j, ++k) {
        if (values == nullptr) {
          irow[k] = r;
          jcol[k] = j;
        } else {
          values[k] = s_.a[r * n + j];
        }
      }
    }
    return true;
  }
  bool eval_h(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index* irow, Ipopt::Index* jcol,
              Ipopt::Number* values) override {
    Ipopt::Index k = 0;
    for (Ipopt::Index i = 0; i < n; ++i) {
      for (Ipopt::Index j = 0; j <= i; ++j, ++k) {
        if (values == nullptr) {
          irow[k] = i;
          jcol[k] = j;
        } else {
          values[k] = obj_factor * s_.h[i * n + j];
        }
      }
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    y_.assign(x, x + n);
  }

 private:
  const Scaled& s_;
  std::vector<double>& y_;
};

void BM_MpcQpIpopt(benchmark::State& state) {
  const auto& qps = recorded_qps();
  const double fs = wavebuoy::testing::wecsim_mpc_options().max_force;
  std::vector<Scaled> sc;
  for (const auto& q : qps) sc.push_back(scale(q, fs));
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", 1e-8);
  app->Options()->SetStringValue("hessian_constant", "yes");
  app->Options()->SetStringValue("jac_c_constant", "yes");
  app->Options()->SetStringValue("jac_d_constant", "yes");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetNumericValue("bound_push", 1e-6);
  app->Options()->SetNumericValue("bound_frac", 1e-6);
  app->Initialize();
  std::size_t failures = 0, iterations = 0;
  for (auto _ : state) {
    failures = iterations = 0;
    std::vector<double> y(sc.front().n, 0.0);
    for (const Scaled& s : sc) {
      Ipopt::SmartPtr<Ipopt::TNLP> nlp = new QpNlp(s, y);
      const Ipopt::ApplicationReturnStatus r = app->OptimizeTNLP(nlp);
      failures += (r == Ipopt::Solve_Succeeded) ? 0 : 1;
      iterations += static_cast<std::size_t>(app->Statistics()->IterationCount());
    }
  }
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["iterations_per_solve"] = static_cast<double>(iterations) / kSolves;
  state.counters["time_per_solve"] = benchmark::Counter(
      static_cast<double>(kSolves),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MpcQpIpopt)->Unit(benchmark::kMillisecond);
#endif

#ifdef WAVEBUOY_BENCH_ALGLIB
// ALGLIB's dense interior point (minqpsetalgodenseipm), for comparison only: GPL-2+ (not a
// candidate for the library; docs/dependencies.md).
void BM_MpcQpAlglibDenseIpm(benchmark::State& state) {
  const auto& qps = recorded_qps();
  const double fs = wavebuoy::testing::wecsim_mpc_options().max_force;
  std::vector<Scaled> sc;
  for (const auto& q : qps) sc.push_back(scale(q, fs));
  const auto n = static_cast<alglib::ae_int_t>(sc.front().n);
  alglib::minqpstate qp;
  alglib::minqpcreate(n, qp);
  std::size_t failures = 0;
  for (auto _ : state) {
    failures = 0;
    std::vector<double> y(sc.front().n, 0.0);
    for (const Scaled& s : sc) {
      const auto rows = static_cast<alglib::ae_int_t>(s.rows);
      alglib::real_2d_array h, a;
      h.setcontent(n, n, s.h.data());
      alglib::real_1d_array g, lo, hi, al, au, y0, out;
      g.setcontent(n, s.g.data());
      std::vector<double> l(s.lo), u(s.hi);
      for (double& v : l) v = std::isfinite(v) ? v : alglib::fp_neginf;
      for (double& v : u) v = std::isfinite(v) ? v : alglib::fp_posinf;
      lo.setcontent(n, l.data());
      hi.setcontent(n, u.data());
      alglib::minqpsetquadraticterm(qp, h, true);
      alglib::minqpsetlinearterm(qp, g);
      alglib::minqpsetbc(qp, lo, hi);
      if (rows > 0) {
        a.setcontent(rows, n, s.a.data());
        al.setcontent(rows, s.al.data());
        au.setcontent(rows, s.au.data());
        alglib::minqpsetlc2dense(qp, a, al, au, rows);
      }
      alglib::minqpsetalgodenseipm(qp, 1e-8);
      const std::vector<double> start = shifted(y, s);
      y0.setcontent(n, start.data());
      alglib::minqpsetstartingpoint(qp, y0);
      alglib::minqpoptimize(qp);
      alglib::minqpreport rep;
      alglib::minqpresults(qp, out, rep);
      failures += rep.terminationtype > 0 ? 0 : 1;
      y.assign(out.getcontent(), out.getcontent() + n);
    }
  }
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["time_per_solve"] = benchmark::Counter(
      static_cast<double>(kSolves),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MpcQpAlglibDenseIpm)->Unit(benchmark::kMillisecond);
#endif

}  // namespace

BENCHMARK_MAIN();
