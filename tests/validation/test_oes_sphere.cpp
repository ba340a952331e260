// Validation of the Cummins dynamics (docs/model.md §14) on the IEA OES Task 10 heaving sphere
// (R = 5 m, m = 261 800 kg; tests/data/oes/README.md, tests/data/bem/): the 1 m free decay
// against the Task 10 participants and HydroChrono, with linear and nonlinear hydrostatics and
// each database (BEMIO .h5, WAMIT .out, Capytaine .nc, Hulme); the linear limit against the
// frequency-domain response at the ten Task 10 regular-wave set-ups; and the state-space memory
// against a direct convolution of the database's K(t). The figures are printed (README tables).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "common/convolution.hpp"
#include "wavebuoy/bem/database.hpp"
#include "wavebuoy/config/config.hpp"
#include "wavebuoy/model/hydro.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy {
namespace {

const std::string kData = WAVEBUOY_TEST_DATA_DIR;
const std::string kH5 = kData + "/bem/sphere.h5";
const std::string kOut = kData + "/bem/sphere.out";
const std::string kNc = kData + "/bem/wecsim_capytaine_sphere_hydrodynamics.nc";
constexpr double kMass = 261800.0, kRadius = 5.0, kRho = 1000.0, kG = 9.81;

struct Table {
  std::vector<std::string> names;  // of the value columns
  std::vector<double> t;
  std::vector<std::vector<double>> cols;
};

// A header line (tab-separated names, or "Time (s)  Heave (m)"), then rows of numbers.
Table read_table(const std::string& path, bool tab_header) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  Table tb;
  std::string line;
  std::getline(in, line);
  if (tab_header) {
    std::stringstream hs(line);
    std::string name;
    std::getline(hs, name, '\t');  // time
    while (std::getline(hs, name, '\t')) {
      while (!name.empty() && (name.back() == '\r' || name.back() == ' ')) name.pop_back();
      tb.names.push_back(name);
    }
  } else {
    tb.names = {"HydroChrono"};
  }
  tb.cols.resize(tb.names.size());
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    double t;
    if (!(ls >> t)) continue;
    tb.t.push_back(t);
    for (auto& c : tb.cols) {
      double v = std::nan("");
      ls >> v;
      c.push_back(v);
    }
  }
  return tb;
}

double z_equilibrium() {
  return hydro::equilibrium_height(kRho, kG, kRadius, kMass, 0.0);
}

// The OES 1 m decay: no waves, no PTO, no drag, released from rest 1 m above equilibrium.
Config oes_config(const std::vector<std::string>& extra) {
  ConfigBuilder b;
  for (const char* o :
       {"buoy.radius=5", "buoy.mass=261800", "water.density=1000", "water.gravity=9.81",
        "hydro.drag_coefficient=0", "pto.type=none", "wave.amplitude=0", "sim.duration=40",
        "sim.output_dt=0.005", "sim.rtol=1e-8", "sim.atol=1e-8"}) {
    b.apply_override(o);
  }
  for (const auto& o : extra) b.apply_override(o);
  Config c = b.build();
  c.sim.initial_z = z_equilibrium() + 1.0;
  return c;
}

std::string file_key(const std::string& path) {
  return "hydro.bem_file=\"" + path + "\"";
}

// Heave about the equilibrium on the run's output grid, interpolated linearly at t.
struct Heave {
  std::vector<double> t, x;
  [[nodiscard]] double at(double tt) const {
    const auto it = std::upper_bound(t.begin(), t.end(), tt);
    if (it == t.begin()) return x.front();
    if (it == t.end()) return x.back();
    const auto i = static_cast<std::size_t>(it - t.begin());
    const double w = (tt - t[i - 1]) / (t[i] - t[i - 1]);
    return x[i - 1] + w * (x[i] - x[i - 1]);
  }
};

Heave decay(const Config& c) {
  const Result r = simulate(c, RunOptions{.record_timeseries = true});
  Heave h;
  h.t = r.series.t;
  for (double z : r.series.z) h.x.push_back(z - r.summary.z_equilibrium_m);
  EXPECT_LT(std::abs(r.summary.energy.residual), 1e-6);
  return h;
}

struct Diff {
  double rms = 0.0, max = 0.0;
};
Diff compare(const Heave& h, const std::vector<double>& t, const std::vector<double>& ref,
             double offset = 0.0) {
  Diff d;
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(ref[i]) || t[i] > 40.0) continue;
    const double e = h.at(t[i]) - (ref[i] + offset);
    sum += e * e;
    d.max = std::max(d.max, std::abs(e));
    ++n;
  }
  d.rms = std::sqrt(sum / static_cast<double>(n));
  return d;
}

const Table& task10() {
  static const Table t = read_table(kData + "/oes/sphere_decay_ref_data.txt", true);
  return t;
}
const Table& hydrochrono() {
  static const Table t = read_table(kData + "/oes/sphere_decay_hc_data.txt", false);
  return t;
}

// Prints the rms and max |difference| against every Task 10 column and HydroChrono.
void report(const char* label, const Heave& h) {
  const Table& ref = task10();
  std::printf("[OES decay] %s\n", label);
  for (std::size_t k = 0; k < ref.names.size(); ++k) {
    const Diff d = compare(h, ref.t, ref.cols[k]);
    std::printf("  %-18s rms %.4f m  max %.4f m\n", ref.names[k].c_str(), d.rms, d.max);
  }
  const Diff d = compare(h, hydrochrono().t, hydrochrono().cols[0], 2.0);
  std::printf("  %-18s rms %.4f m  max %.4f m\n", "HydroChrono", d.rms, d.max);
}

std::size_t column(const std::string& name) {
  const auto& n = task10().names;
  const auto it = std::find(n.begin(), n.end(), name);
  EXPECT_NE(it, n.end()) << name;
  return static_cast<std::size_t>(it - n.begin());
}

const Heave& linear_h5_decay() {
  static const Heave h =
      decay(oes_config({"hydro.radiation=bem", file_key(kH5), "hydro.hydrostatics=linear"}));
  return h;
}

// (a) Linear hydrostatics, sphere.h5 radiation: HydroChrono's pass rule against InWave+H and
// against HydroChrono itself (max |difference| <= 0.02 m, mean square <= 1e-4).
TEST(OesSphere, LinearDecayMatchesTask10AndHydroChrono) {
  const Heave& h = linear_h5_decay();
  report("linear hydrostatics, sphere.h5", h);
  const Table& ref = task10();
  const Diff inwave = compare(h, ref.t, ref.cols[column("InWave+H (Lin)")]);
  EXPECT_LE(inwave.max, 0.02);
  EXPECT_LE(inwave.rms * inwave.rms, 1e-4);
  const Diff hc = compare(h, hydrochrono().t, hydrochrono().cols[0], 2.0);
  EXPECT_LE(hc.max, 0.02);
  EXPECT_LE(hc.rms * hc.rms, 1e-4);
}

// (b) Nonlinear hydrostatics (eq. 4 on the still water, the sphere's exact buoyancy): within the
// participants' spread of each other, and nearer the CFD column than the linear run.
TEST(OesSphere, NonlinearDecayLiesWithinTheParticipantsSpread) {
  const Heave h = decay(oes_config({"hydro.radiation=bem", file_key(kH5)}));
  report("nonlinear hydrostatics, sphere.h5", h);
  const Table& ref = task10();
  // The spread: the largest rms difference between two participants' columns.
  double spread = 0.0;
  for (std::size_t a = 0; a < ref.cols.size(); ++a) {
    for (std::size_t b = a + 1; b < ref.cols.size(); ++b) {
      double sum = 0.0;
      for (std::size_t i = 0; i < ref.t.size(); ++i) {
        const double e = ref.cols[a][i] - ref.cols[b][i];
        sum += e * e;
      }
      spread = std::max(spread, std::sqrt(sum / static_cast<double>(ref.t.size())));
    }
  }
  std::printf("  participants' spread (largest rms between two columns) %.4f m\n", spread);
  for (std::size_t k = 0; k < ref.cols.size(); ++k) {
    EXPECT_LE(compare(h, ref.t, ref.cols[k]).rms, spread) << ref.names[k];
  }
  // The exact buoyancy brings it nearer the CFD (NREL), which has it, than the linear run.
  const std::size_t cfd = column("NREL (CFD)");
  EXPECT_LT(compare(h, ref.t, ref.cols[cfd]).rms,
            0.75 * compare(linear_h5_decay(), ref.t, ref.cols[cfd]).rms);
}

// (c) The same decay from the other databases of the sphere.
TEST(OesSphere, EveryDatabaseGivesTheSameDecay) {
  const Heave& h5 = linear_h5_decay();
  const auto vs_h5 = [&](const Heave& h) {
    double m = 0.0;
    for (std::size_t i = 0; i < h.t.size(); ++i) m = std::max(m, std::abs(h.x[i] - h5.at(h.t[i])));
    return m;
  };
  const Heave out =
      decay(oes_config({"hydro.radiation=bem", file_key(kOut), "hydro.hydrostatics=linear"}));
  const Heave nc =
      decay(oes_config({"hydro.radiation=bem", file_key(kNc), "hydro.hydrostatics=linear"}));
  const Heave hulme = decay(oes_config({"hydro.radiation=hulme", "hydro.hydrostatics=linear"}));
  std::printf(
      "[OES decay] max |difference| to sphere.h5: sphere.out %.5f m, Capytaine .nc "
      "(depth 50 m) %.5f m, Hulme %.5f m\n",
      vs_h5(out), vs_h5(nc), vs_h5(hulme));
  report("linear hydrostatics, sphere.out", out);
  report("linear hydrostatics, Capytaine .nc", nc);
  report("linear hydrostatics, Hulme", hulme);
  EXPECT_LE(vs_h5(out), 1e-3);
  EXPECT_LE(vs_h5(hulme), 0.02);
  EXPECT_LE(vs_h5(nc), 0.03);
}

// (d) The linear limit: linear hydrostatics, excitation and PTO (damper c, no spring) in the ten
// Task 10 regular waves; the steady heave amplitude against |X| A / |-w^2 (m + A) + i w (B + c) +
// C33| with A(w), B(w), X(w) of the database.
TEST(OesSphere, LinearLimitMatchesTheFrequencyDomain) {
  const HeaveDatabase db = read_bem_file(kH5).rescaled(kRho, kG);
  const auto interp = [&](const std::vector<double>& y, double w) {
    const auto it = std::upper_bound(db.omega.begin(), db.omega.end(), w);
    const auto i = static_cast<std::size_t>(it - db.omega.begin());
    const double f = (w - db.omega[i - 1]) / (db.omega[i] - db.omega[i - 1]);
    return y[i - 1] + f * (y[i] - y[i - 1]);
  };
  const std::vector<double> T = {3, 4, 4.4, 5, 6, 7, 8, 9, 10, 11};
  const std::vector<double> A = {0.177, 0.314, 0.380, 0.491, 0.706,
                                 0.961, 1.256, 1.589, 1.962, 2.374};
  const std::vector<double> c = {398.736, 118.150, 90.081,  161.049, 322.292,
                                 479.669, 633.980, 784.083, 932.118, 1077.123};
  std::printf(
      "[OES linear limit] T [s], A [m], c [kN s/m]: simulated / frequency-domain heave "
      "amplitude [m], error\n");
  for (std::size_t k = 0; k < T.size(); ++k) {
    const double w = 2.0 * std::numbers::pi / T[k];
    const double duration = 600.0;
    ConfigBuilder b;
    for (const std::string& o :
         {std::string("buoy.radius=5"), std::string("buoy.mass=261800"),
          std::string("water.density=1000"), std::string("water.gravity=9.81"),
          std::string("hydro.drag_coefficient=0"), std::string("hydro.radiation=bem"),
          file_key(kH5), std::string("hydro.hydrostatics=linear"),
          std::string("hydro.excitation=linear"), std::string("pto.type=linear"),
          "pto.damping=" + std::to_string(c[k] * 1e3), "wave.amplitude=" + std::to_string(A[k]),
          "wave.frequency=" + std::to_string(1.0 / T[k]),
          std::string("wave.phase=1.5707963267948966"), std::string("sim.scheme=rk4"),
          std::string("sim.dt=0.015"), "sim.duration=" + std::to_string(duration),
          std::string("sim.output_dt=0.015")}) {
      b.apply_override(o);
    }
    const Config cfg = b.build();
    const Result r = simulate(cfg, RunOptions{.record_timeseries = true});
    // Least squares of z - z_eq = p cos wt + q sin wt + o over the last ten periods.
    double s[3][3] = {}, rhs[3] = {};
    for (std::size_t i = 0; i < r.series.size(); ++i) {
      const double t = r.series.t[i];
      if (t < duration - 10.0 * T[k]) continue;
      const double f[3] = {std::cos(w * t), std::sin(w * t), 1.0};
      const double y = r.series.z[i] - r.summary.z_equilibrium_m;
      for (int a = 0; a < 3; ++a) {
        rhs[a] += f[a] * y;
        for (int bb = 0; bb < 3; ++bb) s[a][bb] += f[a] * f[bb];
      }
    }
    // Solve the 3 x 3 normal equations (Cramer).
    const auto det3 = [](const double m[3][3]) {
      return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
             m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
             m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    };
    const double d = det3(s);
    double sol[2];
    for (int col = 0; col < 2; ++col) {
      double m[3][3];
      for (int a = 0; a < 3; ++a) {
        for (int bb = 0; bb < 3; ++bb) m[a][bb] = bb == col ? rhs[a] : s[a][bb];
      }
      sol[col] = det3(m) / d;
    }
    const double amplitude = std::hypot(sol[0], sol[1]);
    const std::complex<double> X = db.excitation_at(HeaveDatabase::Excitation::total, w);
    const std::complex<double> Z(-w * w * (kMass + interp(db.added_mass, w)) + db.stiffness,
                                 w * (interp(db.damping, w) + c[k] * 1e3));
    const double expected = std::abs(X) * A[k] / std::abs(Z);
    const double err = amplitude / expected - 1.0;
    std::printf("  T %4.1f  A %.3f  c %8.3f: %.5f / %.5f m  %+.3f %%\n", T[k], A[k], c[k],
                amplitude, expected, 100.0 * err);
    EXPECT_LE(std::abs(err), 0.005) << "T = " << T[k];
  }
}

// (e) The state-space memory against a direct convolution of the database's K(t) (Heun's method
// at K's own step, the memory integral by the trapezoidal rule over the history).
TEST(OesSphere, StateSpaceMemoryMatchesADirectConvolution) {
  const HeaveDatabase db = read_bem_file(kH5).rescaled(kRho, kG);
  ASSERT_GE(db.irf_t.size(), 2u);
  const double h = db.irf_t[1] - db.irf_t[0];
  const double M = kMass + db.added_mass_inf, C = db.stiffness;
  const auto n = static_cast<std::size_t>(std::llround(40.0 / h));
  std::vector<double> K(n + 2, 0.0);
  for (std::size_t i = 0; i < K.size() && i < db.irf_k.size(); ++i) K[i] = db.irf_k[i];
  const std::vector<double> z = testing::convolution_decay(K, M, C, 1.0, h, n);
  const Heave& ss = linear_h5_decay();
  double max_diff = 0.0;
  for (std::size_t i = 0; i <= n; ++i) {
    max_diff = std::max(max_diff, std::abs(ss.at(static_cast<double>(i) * h) - z[i]));
  }
  std::printf(
      "[OES decay] state space (sphere.h5 fit) vs direct convolution of K(t) at dt = %g "
      "s: max |difference| %.5f m\n",
      h, max_diff);
  EXPECT_LE(max_diff, 0.005);
}

}  // namespace
}  // namespace wavebuoy
