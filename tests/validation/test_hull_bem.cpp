// Validation of BEM for any hull (docs/model.md §14.8, docs/validation.md "Hulls: BEM and
// decay"): the free decay of the WEC-Sim cylinder, the WaveBot and the RM3 float (body 1) with
// each file's radiation (WAMIT and Capytaine) against a direct convolution of its K(t); the WAMIT
// and Capytaine curves of each body against each other; C33 of the hull against each file's;
// the linear Froude-Krylov force of the hull (the flat cylinder's closed form) against the files'
// Froude-Krylov part; and the paper's buoy at its real draft (the mesh `wavebuoy hull` writes,
// a BEM file of another draft refused, one of the right draft accepted). Figures printed.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "common/capytaine_nc.hpp"
#include "common/convolution.hpp"
#include "wavebuoy/bem/database.hpp"
#include "wavebuoy/config/config.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/mesh.hpp"
#include "wavebuoy/model/hull.hpp"
#include "wavebuoy/model/waves.hpp"
#include "wavebuoy/run/hull_report.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/run/simulate.hpp"

namespace wavebuoy {
namespace {

namespace fs = std::filesystem;
const std::string kData = WAVEBUOY_TEST_DATA_DIR;
const std::string kBem = kData + "/bem/";
const std::string kProfiles = kData + "/hull_profiles/";
constexpr double kRho = 1000.0, kG = 9.81;

struct Body {
  const char* name;
  const char* profile;  // tests/data/hull_profiles, z = 0 at the still water
  double draft;         // keel depth [m]
  const char* wamit;
  const char* capytaine;
  double z0;        // the decay's initial displacement [m]
  double duration;  // [s]
};
const Body kBodies[] = {
    {"WEC-Sim cylinder", "wecsim_cylinder.csv", 0.63, "cyl.out", "cylinder_hydrodynamics.nc", 0.1,
     20.0},
    {"WaveBot", "wavebot.csv", 0.53, "waveBotBuoy.out", "wecopttool_wavebot_bem.nc", 0.05, 15.0},
    {"RM3 float (body 1)", "rm3_float.csv", 3.0, "rm3.out", "rm3_hydrodynamics.nc", 0.3, 60.0},
};

std::string quoted(const std::string& s) {
  return "\"" + s + "\"";
}

// The body's configuration: its profile at its draft, mass = rho V there, no PTO, no waves, no
// drag, linear hydrostatics and the file's radiation.
Config body_config(const Body& b, const std::string& file,
                   const std::vector<std::string>& more = {}) {
  ConfigBuilder cb;
  for (const std::string& o : std::vector<std::string>{
           "buoy.shape=\"profile\"", "buoy.profile_file=" + quoted(kProfiles + b.profile),
           "buoy.mass=\"equilibrium\"", "buoy.draft=" + std::to_string(b.draft),
           "water.density=1000", "water.gravity=9.81", "hydro.drag_coefficient=0",
           "pto.type=\"none\"", "wave.amplitude=0", "hydro.radiation=\"bem\"",
           "hydro.bem_file=" + quoted(kBem + file), "hydro.hydrostatics=\"linear\"",
           "sim.duration=" + std::to_string(b.duration), "sim.output_dt=0.01", "sim.rtol=1e-9",
           "sim.atol=1e-9"})
    cb.apply_override(o);
  for (const std::string& o : more) cb.apply_override(o);
  return cb.build();
}

struct Decay {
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

// wavebuoy's decay (the state-space radiation, the adaptive integrator) about the equilibrium.
Decay run_decay(Config c, double z0) {
  const std::shared_ptr<const hull::Hull> h = buoy_hull(c);
  const double z_eq = hull_draft(c, *h).z_equilibrium;
  c.sim.initial_z = z_eq + z0;
  const Result r = simulate(c, RunOptions{.record_timeseries = true});
  Decay d;
  d.t = r.series.t;
  for (double z : r.series.z) d.x.push_back(z - z_eq);
  return d;
}

struct DecayPair {
  Decay run, reference;
  double max_diff = 0.0, reference_error = 0.0, c33 = 0.0, m = 0.0, a_inf = 0.0;
};

DecayPair decay_against_convolution(const Body& b, const std::string& file) {
  const Config c = body_config(b, file);
  const HeaveDatabase db = read_bem_file(kBem + file, 1).rescaled(kRho, kG);
  DecayPair p;
  p.run = run_decay(c, b.z0);
  const std::shared_ptr<const hull::Hull> h = buoy_hull(c);
  p.m = buoy_mass(c);
  p.a_inf = db.added_mass_inf;
  // C33: the file's, else the hull's waterplane (the WaveBot's Capytaine 1.4 file has none).
  p.c33 = std::isfinite(db.stiffness) ? db.stiffness
                                      : h->heave_stiffness(kRho, kG, hull_draft(c, *h).water_level);
  const double dt = db.irf_t[1] - db.irf_t[0];
  const auto n = static_cast<std::size_t>(std::llround(b.duration / dt));
  std::vector<double> K(n + 2, 0.0);
  for (std::size_t i = 0; i < K.size() && i < db.irf_k.size(); ++i) K[i] = db.irf_k[i];
  // Heun's method at K's own step, and at half of it (K interpolated linearly): the reference's
  // own discretisation error is their difference.
  const std::vector<double> z = testing::convolution_decay(K, p.m + p.a_inf, p.c33, b.z0, dt, n);
  std::vector<double> K2(2 * n + 2, 0.0);
  for (std::size_t i = 0; i + 1 < K.size(); ++i) {
    K2[2 * i] = K[i];
    K2[2 * i + 1] = 0.5 * (K[i] + K[i + 1]);
  }
  const std::vector<double> z2 =
      testing::convolution_decay(K2, p.m + p.a_inf, p.c33, b.z0, 0.5 * dt, 2 * n);
  for (std::size_t i = 0; i <= n; ++i) {
    p.reference.t.push_back(static_cast<double>(i) * dt);
    p.reference.x.push_back(z2[2 * i]);
    p.max_diff = std::max(p.max_diff, std::abs(p.run.at(static_cast<double>(i) * dt) - z2[2 * i]));
    p.reference_error = std::max(p.reference_error, std::abs(z[i] - z2[2 * i]));
  }
  return p;
}

// The first period and the log decrement of the first two peaks of a decay.
void period_and_decrement(const Decay& d, double& period, double& decrement) {
  std::vector<std::size_t> peaks;
  for (std::size_t i = 1; i + 1 < d.x.size() && peaks.size() < 3; ++i)
    if (d.x[i] > d.x[i - 1] && d.x[i] >= d.x[i + 1] && d.x[i] > 0.0) peaks.push_back(i);
  period = decrement = std::nan("");
  if (peaks.size() < 2) return;
  period = d.t[peaks[1]] - d.t[peaks[0]];
  decrement = std::log(d.x[peaks[0]] / d.x[peaks[1]]);
}

// The decays, each file's against its own K(t), and the two files of each body against each
// other (the difference printed and bounded: the files differ in depth, mesh and method).
TEST(HullBem, FreeDecayMatchesADirectConvolutionForEveryFile) {
  for (const Body& b : kBodies) {
    const DecayPair w = decay_against_convolution(b, b.wamit);
    const DecayPair k = decay_against_convolution(b, b.capytaine);
    double max_wk = 0.0, sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < w.run.t.size(); ++i) {
      const double e = w.run.x[i] - k.run.at(w.run.t[i]);
      max_wk = std::max(max_wk, std::abs(e));
      sum += e * e;
      ++n;
    }
    const double rms_wk = std::sqrt(sum / static_cast<double>(n));
    double tw, dw, tk, dk;
    period_and_decrement(w.run, tw, dw);
    period_and_decrement(k.run, tk, dk);
    std::printf("[hull decay] %s, z0 = %g m, m = %.6g kg\n", b.name, b.z0, w.m);
    std::printf(
        "  %-28s A_inf %.6g kg, C33 %.6g N/m: max |run - convolution| %.3e m (%.3f %% of "
        "z0; the reference's own step error %.3e m); period %.4f s, log decrement %.4f\n",
        b.wamit, w.a_inf, w.c33, w.max_diff, 100 * w.max_diff / b.z0, w.reference_error, tw, dw);
    std::printf(
        "  %-28s A_inf %.6g kg, C33 %.6g N/m: max |run - convolution| %.3e m (%.3f %% of "
        "z0; the reference's own step error %.3e m); period %.4f s, log decrement %.4f\n",
        b.capytaine, k.a_inf, k.c33, k.max_diff, 100 * k.max_diff / b.z0, k.reference_error, tk,
        dk);
    std::printf(
        "  WAMIT against Capytaine: max |difference| %.3e m (%.2f %% of z0), rms %.3e m; "
        "periods %+.2f %%\n",
        max_wk, 100 * max_wk / b.z0, rms_wk, 100 * (tk / tw - 1.0));
    // The reference at half its step: its own error was up to 1.8 % of z0 at the step of K(t).
    EXPECT_LE(w.max_diff, 0.01 * b.z0) << b.name << " " << b.wamit;
    EXPECT_LE(k.max_diff, 0.01 * b.z0) << b.name << " " << b.capytaine;
    // The same body: the first periods within 3 %, the curves within 15 % of z0.
    EXPECT_NEAR(tk / tw, 1.0, 0.03) << b.name;
    EXPECT_LE(max_wk, 0.15 * b.z0) << b.name;
  }
}

// Writes the decays of every file as columns t, x_wamit, x_capytaine per body (the figure of
// docs/validation.md; scripts/plot_hull_decays.py) when WAVEBUOY_HULL_DECAY_CSV names a folder.
TEST(HullBem, DecayCurvesForTheDocs) {
  const char* out = std::getenv("WAVEBUOY_HULL_DECAY_CSV");
  if (!out) GTEST_SKIP() << "set WAVEBUOY_HULL_DECAY_CSV=FOLDER to write the curves";
  for (const Body& b : kBodies) {
    const Decay w = run_decay(body_config(b, b.wamit), b.z0);
    const Decay k = run_decay(body_config(b, b.capytaine), b.z0);
    std::string name = b.profile;
    name = name.substr(0, name.find('.'));
    std::ostringstream s;
    s << "t,wamit,capytaine\n";
    for (std::size_t i = 0; i < w.t.size(); ++i)
      s << w.t[i] << ',' << w.x[i] << ',' << k.at(w.t[i]) << '\n';
    std::ofstream(std::string(out) + "/" + name + "_decay.csv") << s.str();
  }
}

// C33 = rho g A_wp of the hull at the file's draft against each file's (5 %: BodyCheck), and the
// body check passes for each file with its own hull (the WaveBot's Capytaine file has no C33:
// the hull's is used).
TEST(HullBem, StiffnessOfTheHullAgainstEveryFile) {
  for (const Body& b : kBodies)
    for (const char* file : {b.wamit, b.capytaine}) {
      const Config c = body_config(b, file);
      const HeaveDatabase db = read_bem_file(kBem + file, 1).rescaled(kRho, kG);
      const std::shared_ptr<const hull::Hull> h = buoy_hull(c);
      const HullDraft d = hull_draft(c, *h);
      const double c33 = h->heave_stiffness(kRho, kG, d.water_level);
      const double v = h->submerged_volume(d.water_level);
      if (std::isfinite(db.stiffness)) {
        std::printf("[hull C33] %-18s %-28s C33 file %.6g, hull %.6g N/m (%+.3f %%)", b.name, file,
                    db.stiffness, c33, 100 * (c33 / db.stiffness - 1.0));
        EXPECT_NEAR(c33 / db.stiffness, 1.0, 0.005) << file;
      } else {
        std::printf("[hull C33] %-18s %-28s no C33 in the file: the hull's %.6g N/m", b.name, file,
                    c33);
      }
      if (std::isfinite(db.volume)) {
        std::printf("; V file %.6g, hull %.6g m^3 (%+.3f %%)", db.volume, v,
                    100 * (v / db.volume - 1.0));
        EXPECT_NEAR(v / db.volume, 1.0, 0.005) << file;
      }
      std::printf("\n");
      EXPECT_NO_THROW(check_bem_body(c, db)) << file;
    }
}

// The linear Froude-Krylov force of the hull (FkComponent, ring-averaged, on the still water:
// the linear limit; plus the hydrostatic rho g A_wp that the nonlinear buoyancy carries)
// against (a) the flat cylinder's closed form rho g a e^{-kd} 2 pi R J1(kR)/k and (b) the files'
// Froude-Krylov part where they have one: the Capytaine files (cylinder, WaveBot, RM3); the WAMIT
// reports have none (only the total excitation).
TEST(HullBem, LinearFroudeKrylovAgainstTheFiles) {
  const double a = 1e-4;
  for (const Body& b : kBodies) {
    const Config c = body_config(b, b.capytaine);
    const std::shared_ptr<const hull::Hull> h = buoy_hull(c);
    const double z_eq = hull_draft(c, *h).z_equilibrium;
    const double awp = h->waterplane_area(-z_eq);
    const HeaveDatabase db = read_bem_file(kBem + b.capytaine, 1).rescaled(kRho, kG);
    const HeaveDatabase wamit = read_bem_file(kBem + b.wamit, 1);
    EXPECT_TRUE(wamit.froude_krylov.empty()) << b.wamit << " has a Froude-Krylov part now";
    ASSERT_FALSE(db.froude_krylov.empty()) << b.capytaine;
    double worst = 0.0, worst_formula = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < db.omega.size(); ++i) {
      const double w = db.omega[i];
      const double k = wavenumber(w, kG, db.depth);
      if (k * h->max_radius() > 2.0) continue;  // the panel meshes' resolution
      const hull::FkComponent fk(h, k, db.depth, hull::FkPressure::ring);
      // The hull's FK is the incident pressure's dynamic part (the hydrostatic rho g a A_wp is in
      // the buoyancy); BEM's is the whole incident pressure's.
      const double f = fk.force(kRho, kG, z_eq, a, 0.0) / a + kRho * kG * awp;
      const std::complex<double> x = db.froude_krylov[0][i];
      const double e = std::abs(f - x.real()) / std::abs(x);
      worst = std::max(worst, e);
      EXPECT_LT(std::abs(x.imag()), 0.02 * std::abs(x)) << b.capytaine << " omega " << w;
      if (b.draft == 0.63) {  // the flat cylinder's closed form, deep water
        const double R = 0.35, d = 0.63, kd = w * w / kG;
        const hull::FkComponent deep(h, kd, 0.0, hull::FkPressure::ring);
        const double fd = deep.force(kRho, kG, z_eq, a, 0.0) / a + kRho * kG * awp;
        const double closed = kRho * kG * std::exp(-kd * d) * 2 * std::numbers::pi * R *
                              std::cyl_bessel_j(1.0, kd * R) / kd;
        worst_formula = std::max(worst_formula, std::abs(fd / closed - 1.0));
      }
      ++n;
    }
    std::printf(
        "[hull FK] %-18s %zu frequencies (kR <= 2): max |F_hull - F_file| / |F_file| %.3f "
        "%%%s\n",
        b.name, n, 100 * worst,
        b.draft == 0.63 ? (" ; against rho g e^{-kd} 2 pi R J1(kR)/k: " +
                           std::to_string(worst_formula) + " (relative)")
                              .c_str()
                        : "");
    EXPECT_GT(n, 5u);
    EXPECT_LT(worst, 0.03) << b.name;
    if (b.draft == 0.63) EXPECT_LT(worst_formula, 1e-6);
  }
}

// ---- The paper's buoy (R 0.5, m 200, T0 100) at its real draft ----

Config paper(const std::vector<std::string>& more = {}) {
  ConfigBuilder cb;
  for (const std::string& o : more) cb.apply_override(o);
  return cb.build();
}

// A heave database of the 0.5 m sphere for the round trip: Hulme's hemisphere's A(omega), B(omega)
// (the only coefficients of this sphere at hand: there is no BEM solver here), with the displaced
// volume and C33 of `volume` and `awp`. What it proves: the body check keys on the file's volume
// and C33 at the real draft; not that these coefficients are the 0.87 R sphere's.
std::string sphere_file(const std::string& dir, const std::string& name, double rho, double volume,
                        double awp) {
  const HeaveDatabase hu = hulme_hemisphere(0.5, rho, kG);
  testing::CapytaineNc d;
  d.rho = rho;
  d.omega = hu.omega;
  d.added_mass = hu.added_mass;
  d.damping = hu.damping;
  d.volume = volume;
  d.stiffness = rho * kG * awp;
  const std::string p = dir + "/" + name;
  testing::write_capytaine_nc(p, d);
  return p;
}

TEST(HullBem, PaperBuoyRoundTripsAtItsRealDraft) {
  const Config base = paper();
  const HullReport r = hull_report(base);
  const double R = base.buoy.radius;
  std::printf("[paper buoy] equilibrium draft %.5f m = %.4f R; V %.6g m^3, A_wp %.6g m^2\n",
              r.equilibrium.draft, r.equilibrium.draft / R, r.volume, r.waterplane);
  EXPECT_NEAR(r.equilibrium.draft / R, 0.87, 0.01);
  // (1) The mesh at the equilibrium draft, as `wavebuoy hull --gdf` writes it: read back, its
  // panels give the hull's volume and waterplane within the discretisation (0.5 % at 2000).
  const mesh::PanelMesh m = hull_mesh(base, r, 2000);
  const mesh::MeshCheck k = mesh::check_mesh(m);
  std::istringstream gdf(mesh::to_gdf(m, "paper buoy", kG));
  std::string line;
  for (int i = 0; i < 3; ++i) std::getline(gdf, line);
  std::size_t np = 0;
  gdf >> np;
  double v = 0.0, awp = 0.0, zmin = 0.0;
  for (std::size_t p = 0; p < np; ++p) {
    double x[4][3];
    for (auto& q : x) {
      gdf >> q[0] >> q[1] >> q[2];
      zmin = std::min(zmin, q[2]);
    }
    for (const auto& [i1, i2, i3] : {std::array{0, 1, 2}, std::array{0, 2, 3}}) {
      const double az = 0.5 * ((x[i2][0] - x[i1][0]) * (x[i3][1] - x[i1][1]) -
                               (x[i2][1] - x[i1][1]) * (x[i3][0] - x[i1][0]));
      v += (x[i1][2] + x[i2][2] + x[i3][2]) / 3.0 * az;
      awp -= az;
    }
  }
  std::printf(
      "  GDF: %zu panels, keel at %.5f m, V %.6g m^3 (%+.3f %%), A_wp %.6g m^2 (%+.3f %%)\n", np,
      zmin, v, 100 * (v / r.volume - 1), awp, 100 * (awp / r.waterplane - 1));
  EXPECT_EQ(np, k.panels);
  EXPECT_NEAR(zmin, -r.equilibrium.draft, 1e-6);
  EXPECT_NEAR(v / r.volume, 1.0, 0.005);
  EXPECT_NEAR(awp / r.waterplane, 1.0, 0.005);
  // (2) A file of the hemisphere's draft is refused, naming both volumes and the draft.
  const std::string dir = fs::temp_directory_path() / ("wb_paper_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const double rho = base.water.density;
  const std::string hemi =
      sphere_file(dir, "hemisphere.nc", rho, 2.0 / 3.0 * std::numbers::pi * R * R * R,
                  std::numbers::pi * R * R);
  const Config with_hemi = paper({"hydro.radiation=\"bem\"", "hydro.bem_file=" + quoted(hemi)});
  std::string message;
  try {
    check_hydro_inputs(with_hemi);
  } catch (const ConfigError& e) {
    message = e.what();
  }
  std::printf("  hemisphere file: %s\n", message.c_str());
  EXPECT_NE(message.find("the BEM body displaces 0.261799 m^3"), std::string::npos) << message;
  EXPECT_NE(message.find("0.210826 m^3 at its draft 0.4347 m"), std::string::npos) << message;
  EXPECT_NE(message.find("another draft"), std::string::npos) << message;
  // (3) A file of the right draft is accepted, and a run takes it.
  const std::string right = sphere_file(dir, "draft087.nc", rho, r.volume, r.waterplane);
  const Config with_right =
      paper({"hydro.radiation=\"bem\"", "hydro.bem_file=" + quoted(right), "sim.duration=20"});
  EXPECT_NO_THROW(check_hydro_inputs(with_right));
  const Result run = simulate(with_right, RunOptions{});
  std::printf("  right-draft file: accepted; 20 s run, mean power %.4g W\n",
              run.summary.mean_electrical_power_w);
  EXPECT_TRUE(std::isfinite(run.summary.mean_electrical_power_w));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wavebuoy
