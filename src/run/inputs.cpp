// The inputs of a run derived from its configuration, above the model (docs/model.md §1, §2): the
// physical parameters of the buoy and of the bench, and the sea, loaded and synthesised once per
// study (SeaCache).
#include "wavebuoy/run/inputs.hpp"

#include <fmt/format.h>

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <vector>

#include "wavebuoy/bem/database.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/sea/ndbc.hpp"

namespace wavebuoy {

// docs/model.md §1, §4: the drivetrain and load relay of a configuration (buoy and bench alike).
Drivetrain drivetrain_params(const Config& c) {
  Drivetrain d;
  d.G = transmission(c.pto.chain_ratio, c.pto.gear_ratio, c.pto.sprocket_radius);
  d.inertia = c.pto.inertia;
  d.friction = c.pto.friction;
  d.back_torque = c.generator.back_torque;
  d.start_torque = c.generator.start_torque;
  d.power_constant = c.generator.power_constant;
  if (c.generator.model == GeneratorModel::circuit) set_circuit(d, generator_circuit(c));
  return d;
}

LoadRelay relay_params(const Config& c) {
  return {c.control.threshold_rpm, c.control.threshold_rpm - c.control.hysteresis_rpm};
}

namespace {

// The time-step rule of the synthesised seas (config validation: sim.dt at most a tenth of the
// shortest period) for the seas read from files (a record, a measured spectrum), whose highest
// frequency is known only once they are read: that of their highest component.
void check_sea_dt(const Config& c, const Sea& sea) {
  if (c.wave.type != WaveType::record && c.wave.type != WaveType::spectrum) return;
  double omega_max = 0.0;
  for (const WaveComponent& w : sea.components) omega_max = std::max(omega_max, w.omega);
  if (!(omega_max > 0.0)) return;
  const double f_hi = omega_max / (2.0 * std::numbers::pi);
  if (c.sim.dt > 0.1 / f_hi * (1.0 + 1e-12)) {
    throw ConfigError(
        SourceLocation{"sim.dt"}, "sim.dt",
        fmt::format("sim.dt = {:g} s is above a tenth of the shortest wave period of the {} "
                    "({:g} s at {:g} Hz): give a smaller sim.dt, or a lower wave.f_max",
                    c.sim.dt, c.wave.type == WaveType::record ? "record" : "measured spectrum",
                    1.0 / f_hi, f_hi));
  }
}

}  // namespace

// docs/model.md §1: parameters from the configuration.
BuoyParams buoy_params(const Config& c, const Sea& sea) {
  check_sea_dt(c, sea);
  BuoyParams p;
  p.rho = c.water.density;
  p.g = c.water.gravity;
  p.R = c.buoy.radius;
  p.m = buoy_mass(c);  // buoy.mass, or rho V at buoy.draft (docs/model.md §18)
  // docs/model.md §14: without a chain there is no spool tension.
  p.T0 = c.pto.type == PtoKind::chain ? c.pto.spool_tension : 0.0;
  p.Cd = c.hydro.drag_coefficient;
  p.froude_krylov = c.hydro.froude_krylov;
  p.drag_relative = c.hydro.drag_model == DragModel::relative;
  p.drive = drivetrain_params(c);
  p.relay = relay_params(c);
  p.sea = sea;  // docs/model.md §2: regular, synthesised or measured sea
  // docs/model.md §18: a hull other than the sphere, or the sphere with the ring-averaged pressure
  // (its zone through the general path); the sphere with the axis pressure keeps §3's closed forms.
  if (c.buoy.shape != hull::Shape::sphere || c.hydro.fk_pressure != hull::FkPressure::axis) {
    p.hull = buoy_hull(c);
    p.fk_pressure = c.hydro.fk_pressure;
  }
  return p;
}

BuoyParams buoy_params(const Config& c) {
  return buoy_params(c, sea_from_config(c));
}

bool cummins_active(const Config& c) {
  return c.hydro.radiation != Radiation::none ||
         c.hydro.excitation != ExcitationModel::froude_krylov ||
         c.hydro.hydrostatics != Hydrostatics::nonlinear || c.pto.type != PtoKind::chain ||
         !std::isnan(c.sim.initial_z) || c.sim.initial_zdot != 0.0;
}

namespace {

// docs/model.md §14: a configuration's hydrodynamic database (rescaled to its rho, g) and the
// state-space fit of its radiation, read and fitted once per (file contents, R, rho, g) and
// shared.
struct CumminsHydro {
  HeaveDatabase db;
  bool has_db = false;
  RadiationFit fit;
  bool has_fit = false;
};

// A file's identity for the cache: its canonical path, and a hash of its contents. Hashing reads
// the file; the hash of an unchanged file (same device, inode, size, modification and change
// times in ns) is reused, but only when the file was last modified more than 2 s before it was
// hashed (a file rewritten within the file system's timestamp granularity could otherwise keep
// its times: Git's "racily clean" rule).
struct FileStamp {
  std::uint64_t dev = 0, ino = 0, size = 0;
  std::int64_t mtime_ns = 0, ctime_ns = 0;
  bool operator==(const FileStamp&) const = default;
};

std::string file_key(const std::string& path) {
  namespace fs = std::filesystem;
  struct ::stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return {};  // read_bem_file says why
  std::error_code ec;
  fs::path canon = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) canon = fs::absolute(path);
  FileStamp stamp;
  stamp.dev = static_cast<std::uint64_t>(st.st_dev);
  stamp.ino = static_cast<std::uint64_t>(st.st_ino);
  stamp.size = static_cast<std::uint64_t>(st.st_size);
  stamp.mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  stamp.ctime_ns = static_cast<std::int64_t>(st.st_ctim.tv_sec) * 1000000000 + st.st_ctim.tv_nsec;
  struct Hashed {
    FileStamp stamp;
    std::uint64_t hash = 0;
    std::int64_t hashed_at_ns = 0;
  };
  static std::mutex mu;
  static std::map<std::string, Hashed, std::less<>> hashes;
  const std::int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                  std::chrono::system_clock::now().time_since_epoch())
                                  .count();
  {
    const std::lock_guard<std::mutex> lock(mu);
    if (const auto it = hashes.find(canon.string());
        it != hashes.end() && it->second.stamp == stamp &&
        it->second.hashed_at_ns - stamp.mtime_ns > 2'000'000'000 &&
        it->second.hashed_at_ns - stamp.ctime_ns > 2'000'000'000)
      return fmt::format("{}|{}|{:016x}", canon.string(), stamp.size, it->second.hash);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a, 64 bits
  std::vector<char> buf(1 << 16);
  std::uint64_t bytes = 0;
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    for (std::size_t i = 0; i < got; ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 1099511628211ull;
    }
    bytes += got;
  }
  const std::lock_guard<std::mutex> lock(mu);
  if (hashes.size() >= 256) hashes.clear();
  hashes[canon.string()] = {stamp, h, now_ns};
  return fmt::format("{}|{}|{:016x}", canon.string(), bytes, h);
}

std::shared_ptr<const CumminsHydro> cummins_hydro(const Config& c) {
  static std::mutex mu;
  static std::map<std::string, std::shared_ptr<const CumminsHydro>, std::less<>> cache;
  const bool use_file = !c.hydro.bem_file.empty();
  // A file is keyed on its canonical path and contents, never on the path as written: a replaced
  // or deleted file, or a relative path after a change of directory, is read again.
  const std::string file = use_file ? file_key(c.hydro.bem_file) : std::string();
  const bool cacheable = !use_file || !file.empty();
  const std::string key =
      fmt::format("{}|{}|{}|{}|{}|{}|{}", static_cast<int>(c.hydro.radiation), use_file, file,
                  c.hydro.bem_body, c.buoy.radius, c.water.density, c.water.gravity);
  if (cacheable) {
    const std::lock_guard<std::mutex> lock(mu);
    if (const auto it = cache.find(key); it != cache.end()) return it->second;
  }
  auto h = std::make_shared<CumminsHydro>();
  const double R = c.buoy.radius;
  if (use_file) {
    h->db = read_bem_file(c.hydro.bem_file, static_cast<std::size_t>(c.hydro.bem_body))
                .rescaled(c.water.density, c.water.gravity);
    h->has_db = true;
  } else if (c.hydro.radiation == Radiation::hulme) {
    h->db = hulme_hemisphere(R, c.water.density, c.water.gravity);
    h->has_db = true;
  }
  if (c.hydro.radiation != Radiation::none) {
    h->fit = fit_radiation(h->db);
    h->has_fit = true;
  }
  const std::lock_guard<std::mutex> lock(mu);
  if (!cacheable) return h;
  if (cache.size() >= 64) cache.clear();
  return cache.emplace(key, std::move(h)).first->second;
}

[[noreturn]] void body_error(const Config& c, const std::string& what) {
  throw ConfigError(SourceLocation{"hydro.bem_file"}, "hydro.bem_file",
                    fmt::format("hydro.bem_file {}: {}: the database is of another body than the "
                                "buoy (docs/model.md §14.2, \"The body check\")",
                                c.hydro.bem_file, what));
}

// docs/model.md §14.2, "The body check", §14.8: the database must describe the buoy: its hull at
// the run's draft (hull_draft). Every quantity the file has is compared with the hull's (the
// database is at the configuration's rho, g).
}  // namespace

void check_bem_body(const Config& c, const HeaveDatabase& db) {
  const double rho = c.water.density, g = c.water.gravity;
  const double pi = std::numbers::pi;
  const std::shared_ptr<const hull::Hull> hull = buoy_hull(c);
  const bool sphere = hull->shape() == hull::Shape::sphere;
  const double R = c.buoy.radius;
  HullDraft d;
  try {
    d = hull_draft(c, *hull);
  } catch (const std::exception&) {
    return;  // a buoy that cannot float is refused by the configuration's own checks
  }
  const std::string shape =
      sphere ? fmt::format("the sphere of buoy.radius = {:g} m", R)
             : fmt::format("the buoy.shape = \"{}\" hull", hull::shape_name(hull->shape()));
  const double v_hull = hull->submerged_volume(d.water_level);
  if (std::isfinite(db.volume) && std::abs(db.volume - v_hull) > BodyCheck::volume * v_hull) {
    body_error(c, fmt::format("the BEM body displaces {:.6g} m^3, but {} displaces {:.6g} m^3 at "
                              "its draft {:.4g} m ({}){} (more than {:g} % apart): a BEM run of "
                              "another draft or body? (`wavebuoy hull` writes the mesh at this "
                              "draft)",
                              db.volume, shape, v_hull, d.draft, d.origin,
                              sphere ? fmt::format("; the hemisphere (2/3) pi R^3 is {:.6g} m^3",
                                                   2.0 / 3.0 * pi * R * R * R)
                                     : std::string(),
                              100.0 * BodyCheck::volume));
  }
  const double awp = hull->waterplane_area(d.water_level);
  const double c_hull = rho * g * awp;
  if (std::isfinite(db.stiffness) &&
      std::abs(db.stiffness - c_hull) > BodyCheck::stiffness * c_hull) {
    body_error(c, fmt::format("C33 = {:.6g} N/m, but {} gives rho g A_wp = {:.6g} N/m at its draft "
                              "{:.4g} m ({}){}; accepted: {:g} % either side",
                              db.stiffness, shape, c_hull, d.draft, d.origin,
                              sphere ? fmt::format(" (rho g pi R^2 = {:.6g} N/m at the hemisphere)",
                                                   rho * g * pi * R * R)
                                     : std::string(),
                              100.0 * BodyCheck::stiffness));
  }
  if (sphere) {
    const double hemisphere = 2.0 / 3.0 * pi * R * R * R;
    const double a_hat = db.added_mass_inf / (rho * hemisphere);
    if (!(a_hat >= BodyCheck::added_mass_inf_lo && a_hat <= BodyCheck::added_mass_inf_hi)) {
      body_error(c, fmt::format("A_inf = {:.6g} kg is {:.4g} rho (2/3) pi R^3 at buoy.radius = "
                                "{:g} m (rho V = {:.6g} kg; the hemisphere's is 0.5, accepted {:g} "
                                "to {:g})",
                                db.added_mass_inf, a_hat, R, rho * hemisphere,
                                BodyCheck::added_mass_inf_lo, BodyCheck::added_mass_inf_hi));
    }
  } else {
    const double r = hull->max_radius(), disk = rho * 4.0 / 3.0 * r * r * r;
    const double a_hat = db.added_mass_inf / disk;
    if (!(a_hat >= BodyCheck::added_mass_inf_disk_lo &&
          a_hat <= BodyCheck::added_mass_inf_disk_hi)) {
      body_error(c,
                 fmt::format("A_inf = {:.6g} kg is {:.4g} times rho (4/3) r^3 = {:.6g} kg, the "
                             "floating disk of {}'s largest radius r = {:g} m (accepted {:g} to "
                             "{:g})",
                             db.added_mass_inf, a_hat, disk, shape, r,
                             BodyCheck::added_mass_inf_disk_lo, BodyCheck::added_mass_inf_disk_hi));
    }
  }
  const double a_max = sphere ? pi * R * R : hull->projected_area(hull->top());
  const double x_max = rho * g * a_max;
  for (const auto& row : db.excitation) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      const double x = std::abs(row[i]);
      if (x > (1.0 + BodyCheck::excitation) * x_max) {
        body_error(c, fmt::format("|X(omega = {:.4g} rad/s)| = {:.6g} N/m, but the buoy's "
                                  "hydrostatic force per metre of wave, rho g A_max = {:.6g} N/m "
                                  "({}{}), bounds it (accepted: {:g} % above)",
                                  db.omega[i], x, x_max, sphere ? "rho g pi R^2 of " : "", shape,
                                  100.0 * BodyCheck::excitation));
      }
    }
  }
}

namespace {

// The database and fit a configuration uses, checked for the buoy and for the fit's criteria.
std::shared_ptr<const CumminsHydro> checked_hydro(const Config& c) {
  std::shared_ptr<const CumminsHydro> h = cummins_hydro(c);
  if (!c.hydro.bem_file.empty() && h->has_db) check_bem_body(c, h->db);
  if (h->has_fit && !h->fit.met && !c.hydro.accept_poor_fit) {
    const RadiationFitOptions fo;
    throw ConfigError(
        SourceLocation{c.hydro.bem_file.empty() ? std::string("hydro.radiation")
                                                : std::string("hydro.bem_file")},
        "hydro.accept_poor_fit",
        fmt::format("the radiation fit of {} misses its criteria (CRITERIA NOT MET: best order "
                    "{}, R^2 {:.6f} (>= {:g} wanted), max|K_fit - K| / max|K| {:.3e} (<= {:g} "
                    "wanted), max|B_fit - B| / max B {:.3e}): see `wavebuoy hydro`; set "
                    "hydro.accept_poor_fit = true to use it anyway",
                    c.hydro.bem_file.empty() ? std::string("hulme") : c.hydro.bem_file,
                    h->fit.order, h->fit.r2, fo.min_r2, h->fit.max_kernel_relative,
                    fo.max_kernel_error, h->fit.damping_error));
  }
  return h;
}

}  // namespace

HullDraft hull_draft(const Config& c, const hull::Hull& h) {
  const double rho = c.water.density, g = c.water.gravity;
  const double T0 = c.pto.type == PtoKind::chain ? c.pto.spool_tension : 0.0;
  HullDraft d;
  const double m = buoy_mass(c);
  d.z_equilibrium = h.equilibrium_height(rho, g, m, T0);
  if (c.buoy.draft > 0.0) {
    d.draft = c.buoy.draft;
    d.water_level = h.keel() + d.draft;
    d.origin = fmt::format("buoy.draft = {:g} m", c.buoy.draft);
  } else {
    d.water_level = -d.z_equilibrium;
    d.draft = h.draft(d.z_equilibrium);
    d.origin =
        fmt::format("the static equilibrium of buoy.mass = {:g} kg{}", m,
                    T0 > 0.0 ? fmt::format(" with pto.spool_tension = {:g} N", T0) : std::string());
  }
  return d;
}

void check_hydro_inputs(const Config& c) {
  if (c.hydro.radiation != Radiation::none || !c.hydro.bem_file.empty()) checked_hydro(c);
}

nlohmann::json radiation_fit_json(const Config& c) {
  if (c.hydro.radiation == Radiation::none) return nullptr;
  const std::shared_ptr<const CumminsHydro> h = checked_hydro(c);
  const RadiationFit& f = h->fit;
  nlohmann::json j;
  j["source"] = c.hydro.bem_file.empty() ? std::string("hulme") : c.hydro.bem_file;
  j["order"] = f.order;
  j["r2"] = f.r2;
  j["max_kernel_relative"] = f.max_kernel_relative;
  j["max_kernel_error"] = f.max_kernel_error;
  j["damping_error"] = f.damping_error;
  j["added_mass_error"] = f.added_mass_error;
  j["min_damping_relative"] = f.min_damping_relative;
  j["met"] = f.met;
  j["accepted_poor_fit"] = !f.met;
  j["warnings"] = h->db.warnings;
  return j;
}

namespace {
// The buoy's own waterplane stiffness rho g A_wp at its static equilibrium: the sphere's
// rho g pi (R^2 - z_eq^2), or the hull's (docs/model.md §18.2).
double waterplane_stiffness(const Config& c) {
  const double R = c.buoy.radius, rho = c.water.density, g = c.water.gravity;
  const double T0 = c.pto.type == PtoKind::chain ? c.pto.spool_tension : 0.0;
  if (c.buoy.shape != hull::Shape::sphere) {
    const auto h = buoy_hull(c);
    return h->heave_stiffness(rho, g, -h->equilibrium_height(rho, g, buoy_mass(c), T0));
  }
  const double z_eq = hydro::equilibrium_height(rho, g, R, buoy_mass(c), T0);
  return rho * g * std::numbers::pi * (R * R - z_eq * z_eq);
}
}  // namespace

double hydrostatic_stiffness(const Config& c, const CumminsParams& p) {
  if (p.hydrostatics == Hydrostatics::linear) return p.stiffness;
  return waterplane_stiffness(c);
}

CumminsParams cummins_params(const Config& c, const Sea& sea) {
  CumminsParams p;
  std::shared_ptr<const CumminsHydro> h;
  if (c.hydro.radiation != Radiation::none || !c.hydro.bem_file.empty()) h = checked_hydro(c);
  if (h && h->has_fit) p.radiation = h->fit.model;
  p.hydrostatics = c.hydro.hydrostatics;
  if (p.hydrostatics == Hydrostatics::linear) {
    if (h && !c.hydro.bem_file.empty() && std::isfinite(h->db.stiffness)) {
      p.stiffness = h->db.stiffness;
    } else {  // the buoy's waterplane at the static equilibrium
      p.stiffness = waterplane_stiffness(c);
    }
  }
  p.excitation = c.hydro.excitation;
  if (p.excitation != ExcitationModel::froude_krylov) {
    const bool total = p.excitation == ExcitationModel::linear;
    if (!h || !h->has_db || (total ? !h->db.has_excitation() : h->db.diffraction.empty())) {
      throw ConfigError(SourceLocation{"hydro.bem_file"}, "hydro.excitation",
                        fmt::format("hydro.excitation = \"{}\" needs {} coefficients, and the "
                                    "BEM database {} has none",
                                    total ? "linear" : "froude_krylov_diffraction",
                                    total ? "excitation" : "diffraction", c.hydro.bem_file));
    }
    for (const WaveComponent& w : sea.components) {
      const std::complex<double> X = h->db.excitation_at(
          total ? HeaveDatabase::Excitation::total : HeaveDatabase::Excitation::diffraction,
          w.omega);
      if (!std::isfinite(X.real()) || !std::isfinite(X.imag())) {
        throw ConfigError(
            SourceLocation{"hydro.bem_file"}, "hydro.excitation",
            fmt::format("the {} coefficient of the BEM database {} at omega = {:g} "
                        "rad/s is not a number (the file has none there)",
                        total ? "excitation" : "diffraction", c.hydro.bem_file, w.omega));
      }
      p.excitation_modulus.push_back(std::abs(X));
      p.excitation_phase.push_back(std::arg(X));
    }
  }
  p.pto = c.pto.type;
  p.pto_damping = c.pto.damping;
  p.pto_stiffness = c.pto.stiffness;
  p.pto_efficiency = c.control.efficiency;
  if (c.pto.type == PtoKind::linear && c.pto.stiffness < 0.0) {
    // docs/model.md §17.1: reactive control may soften the buoy, not make it statically unstable.
    const double c33 = hydrostatic_stiffness(c, p);
    if (!(c33 + c.pto.stiffness > 0.0)) {
      throw ConfigError(SourceLocation{"pto.stiffness"}, "pto.stiffness",
                        fmt::format("pto.stiffness = {:g} N/m with the hydrostatic stiffness C33 = "
                                    "{:g} N/m leaves C33 + k = {:g} N/m <= 0: the buoy would be "
                                    "statically unstable (reactive control needs C33 + k > 0)",
                                    c.pto.stiffness, c33, c33 + c.pto.stiffness));
    }
  }
  p.has_initial_z = !std::isnan(c.sim.initial_z);
  p.initial_z = p.has_initial_z ? c.sim.initial_z : 0.0;
  p.initial_zdot = c.sim.initial_zdot;
  return p;
}

BenchParams bench_params(const Config& c) {
  BenchParams p;
  p.amplitude = c.bench.amplitude;
  p.frequency = c.bench.frequency;
  p.T0 = c.pto.spool_tension;
  p.both = c.bench.rectifier == Rectifier::both;
  p.policy = c.control.policy;
  p.drive = drivetrain_params(c);
  p.relay = relay_params(c);
  return p;
}

DiscreteSpectrum config_spectrum(const Config& c) {
  const WaveConfig& w = c.wave;
  const int n = static_cast<int>(w.components);
  if (w.type == WaveType::pm || w.type == WaveType::jonswap) {
    const double gamma = w.type == WaveType::pm ? 1.0 : w.gamma;
    const double tp = w.tp > 0.0 ? w.tp : w.te / te_over_tp(gamma);
    const double fp = 1.0 / tp;
    const double lo = w.f_min > 0.0 ? w.f_min : auto_f_min(fp);
    const double hi = w.f_max > 0.0 ? w.f_max : auto_f_max(fp);
    const double hs = w.hs;
    return discretize([=](double f) { return jonswap(f, hs, tp, gamma); }, lo, hi, n,
                      w.frequency_grid);
  }
  if (w.type == WaveType::spectrum) {
    const SwdenData data = read_swden(w.spectrum_file, "wave.spectrum_file");
    const auto row = static_cast<std::size_t>(w.spectrum_row);
    if (row >= data.density.size()) {
      throw ConfigError(SourceLocation{w.spectrum_file}, "wave.spectrum_row",
                        fmt::format("wave.spectrum_row = {} but the file has {} spectra", row,
                                    data.density.size()));
    }
    const DiscreteSpectrum measured = swden_spectrum(data, row);
    const double lo = w.f_min > 0.0 ? w.f_min : measured.f.front();
    const double hi = w.f_max > 0.0 ? w.f_max : measured.f.back();
    return discretize([&](double f) { return interpolate(measured, f); }, lo, hi, n,
                      w.frequency_grid);
  }
  return {};
}

Sea sea_from_config(const Config& c) {
  const WaveConfig& w = c.wave;
  const double g = c.water.gravity;
  if (w.type == WaveType::regular) {
    return Sea::regular(w.amplitude, w.frequency, w.phase, g, w.depth, w.ramp);
  }
  Sea sea;
  sea.depth = w.depth;
  sea.ramp.duration = w.ramp;
  if (w.type == WaveType::record) {
    sea.components = record_components(read_elevation_record(w.record_file, "wave.record_file"), g,
                                       w.depth, w.f_max);
  } else {
    sea.components =
        random_phase_components(config_spectrum(c), static_cast<std::uint64_t>(w.seed), g, w.depth);
  }
  if (sea.components.empty()) {
    throw ConfigError(SourceLocation{"wave.type"}, "wave.type",
                      "the sea has no wave components (an empty or all-zero spectrum/record)");
  }
  return sea;
}

namespace {

// Every input of sea_from_config(): the wave section and gravity, as exact text.
std::string sea_key(const Config& c) {
  const WaveConfig& w = c.wave;
  return fmt::format("{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}",
                     static_cast<int>(w.type), w.amplitude, w.frequency, w.depth, w.phase, w.ramp,
                     w.hs, w.tp, w.te, w.gamma, w.seed, w.components,
                     static_cast<int>(w.frequency_grid), w.f_min, w.f_max, w.spectrum_row,
                     c.water.gravity, w.spectrum_file.size(), w.spectrum_file, w.record_file);
}

}  // namespace

std::shared_ptr<const Sea> SeaCache::get(const Config& config) {
  // A regular wave costs nothing to build: no key, no lock.
  if (config.wave.type == WaveType::regular) {
    return std::make_shared<const Sea>(sea_from_config(config));
  }
  const std::string key = sea_key(config);
  {
    const std::lock_guard<std::mutex> lock(mu_);
    if (const auto it = seas_.find(key); it != seas_.end()) return it->second;
  }
  // Loaded outside the lock (files, synthesis); two threads asking for the same new sea at once
  // both compute it, and the first stored is kept: the two are identical.
  auto sea = std::make_shared<const Sea>(sea_from_config(config));
  const std::lock_guard<std::mutex> lock(mu_);
  if (seas_.size() >= max_entries) seas_.clear();
  return seas_.emplace(key, std::move(sea)).first->second;
}

std::size_t SeaCache::size() const {
  const std::lock_guard<std::mutex> lock(mu_);
  return seas_.size();
}

}  // namespace wavebuoy
