// Cross-key validation of a complete configuration (the checks of ConfigBuilder::build).
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <span>
#include <string_view>
#include <utility>

#include <fmt/format.h>

#include "config_detail.hpp"
#include "wavebuoy/config/config.hpp"
#include "wavebuoy/sea/spectra.hpp"

namespace wavebuoy {

using namespace config_detail;

namespace {

SourceLocation locate(const WhereMap& where, std::initializer_list<std::string_view> keys) {
  for (std::string_view k : keys) {
    const auto it = where.find(k);
    if (it != where.end()) return it->second;
  }
  return plain_location("default");
}

[[noreturn]] void fail(const WhereMap& where, std::initializer_list<std::string_view> keys,
                       const std::string& message) {
  throw ConfigError(locate(where, keys), std::string(*keys.begin()), message);
}

// docs/model.md §18: the hull's keys. Each shape takes its own keys and refuses the others', naming
// the key; the profile is checked point by point (hull::validate). Returns the hull.
std::shared_ptr<const hull::Hull> validate_hull(const Config& c, const WhereMap& where) {
  const BuoyConfig& b = c.buoy;
  const std::string shape = hull::shape_name(b.shape);
  const auto refuse = [&](const char* key, const std::string& applies) {
    throw ConfigError(
        locate(where, {key, "buoy.shape"}), key,
        fmt::format("{} applies to {}, not to buoy.shape = \"{}\"", key, applies, shape));
  };
  if (b.shape != hull::Shape::cylinder && b.height != 0.0) {
    refuse("buoy.height", "buoy.shape = \"cylinder\"");
  }
  if (b.shape != hull::Shape::profile) {
    if (!b.profile.empty()) refuse("buoy.profile", "buoy.shape = \"profile\"");
    if (!b.profile_file.empty()) refuse("buoy.profile_file", "buoy.shape = \"profile\"");
  }
  if (b.shape == hull::Shape::cylinder && !(b.height > 0.0)) {
    fail(where, {"buoy.height", "buoy.shape"},
         "buoy.shape = \"cylinder\" needs buoy.height > 0 (the cylinder's height)");
  }
  if (b.shape == hull::Shape::profile) {
    static const BuoyConfig defaults;
    if (where.count("buoy.radius") != 0 || b.radius != defaults.radius) {
      refuse("buoy.radius", "buoy.shape = \"sphere\" and \"cylinder\" (a profile gives its radii)");
    }
    if (b.profile.empty() == b.profile_file.empty()) {
      fail(where, {b.profile.empty() ? "buoy.shape" : "buoy.profile_file", "buoy.profile"},
           b.profile.empty() ? "buoy.shape = \"profile\" needs buoy.profile (inline points) or "
                               "buoy.profile_file (a CSV file)"
                             : "give buoy.profile or buoy.profile_file, not both");
    }
  }
  if (b.shape != hull::Shape::sphere && c.hydro.radiation == Radiation::hulme) {
    fail(where, {"hydro.radiation", "buoy.shape"},
         fmt::format("hydro.radiation = \"hulme\" is Hulme's floating hemisphere: buoy.shape = "
                     "\"{}\" needs a BEM database of its own (hydro.radiation = \"bem\", "
                     "hydro.bem_file)",
                     shape));
  }
  if (b.draft != 0.0 && !b.mass_equilibrium) {
    fail(where, {"buoy.draft", "buoy.mass"},
         "buoy.draft is the design draft of buoy.mass = \"equilibrium\" (a mass given as a "
         "number needs none)");
  }
  std::shared_ptr<const hull::Hull> h;
  if (b.shape == hull::Shape::profile && b.profile_file.empty()) {
    hull::Profile p;
    for (const auto& row : b.profile) p.points.push_back({row[0], row[1], row[2]});
    try {
      h = std::make_shared<const hull::Hull>(hull::Hull::profile(p));
    } catch (const std::invalid_argument& e) {
      fail(where, {"buoy.profile"}, fmt::format("buoy.profile: {}", e.what()));
    }
  } else {
    h = buoy_hull(c);  // the CSV's errors carry its file:line:column
  }
  if (b.mass_equilibrium && !(b.draft > 0.0 && b.draft < h->height())) {
    fail(where, {"buoy.draft", "buoy.mass"},
         fmt::format("buoy.mass = \"equilibrium\" needs buoy.draft, the keel's depth below the "
                     "still water, in (0, {}) m (the hull's height; got {})",
                     format_real(h->height()), format_real(b.draft)));
  }
  return h;
}

// docs/model.md §15: the circuit generator's keys. Paper: none of them given. Circuit: either
// directly (generator.ke > 0, with the winding and load keys) or by a rated point (rated_power,
// rated_rpm, rated_efficiency, and corner_rpm or winding_inductance), never both.
void validate_generator_circuit(const Config& c, const WhereMap& where) {
  const GeneratorConfig& g = c.generator;
  struct Given {
    const char* key;
    double value;
  };
  const Given direct[] = {{"generator.ke", g.ke},
                          {"generator.winding_resistance", g.winding_resistance}};
  const Given rated[] = {{"generator.rated_power", g.rated_power},
                         {"generator.rated_rpm", g.rated_rpm},
                         {"generator.rated_efficiency", g.rated_efficiency},
                         {"generator.corner_rpm", g.corner_rpm}};
  if (g.model == GeneratorModel::paper) {
    for (const auto& list : {std::span<const Given>(direct), std::span<const Given>(rated)}) {
      for (const Given& k : list) {
        if (k.value != 0.0) {
          throw ConfigError(locate(where, {k.key}), k.key,
                            fmt::format("{} is a key of the circuit generator: set "
                                        "generator.model = \"circuit\" to use it (the paper's "
                                        "law, eq. 10, has generator.back_torque and "
                                        "generator.power_constant)",
                                        k.key));
        }
      }
    }
    if (g.winding_inductance != 0.0) {
      fail(where, {"generator.winding_inductance", "generator.model"},
           "generator.winding_inductance is a key of the circuit generator: set generator.model "
           "= \"circuit\" to use it");
    }
    return;
  }
  const bool by_rated = g.rated_power != 0.0 || g.rated_rpm != 0.0 || g.rated_efficiency != 0.0 ||
                        g.corner_rpm != 0.0;
  if (by_rated) {
    for (const Given& k : direct) {
      if (k.value != 0.0) {
        throw ConfigError(
            locate(where, {k.key}), k.key,
            fmt::format("{} = {} and the rated point (generator.rated_*) both define the circuit "
                        "generator: give one of them (docs/model.md §15)",
                        k.key, format_real(k.value)));
      }
    }
    for (const Given& k : std::span<const Given>(rated).first(3)) {
      if (!(k.value > 0.0)) {
        throw ConfigError(locate(where, {k.key, "generator.rated_power"}), k.key,
                          fmt::format("the circuit generator's rated point needs {} > 0 (give "
                                      "generator.rated_power, generator.rated_rpm and "
                                      "generator.rated_efficiency, docs/model.md §15)",
                                      k.key));
      }
    }
    if (!(g.rated_efficiency <= 1.0)) {
      fail(where, {"generator.rated_efficiency"},
           fmt::format("generator.rated_efficiency = {} is above 1: the electrical output would "
                       "exceed the shaft input",
                       format_real(g.rated_efficiency)));
    }
    if (g.corner_rpm > 0.0 && g.winding_inductance != 0.0) {
      fail(where, {"generator.corner_rpm", "generator.winding_inductance"},
           "generator.corner_rpm and generator.winding_inductance both fix the inductance of "
           "the rated circuit generator: give one of them (or neither: no inductance)");
    }
    return;
  }
  if (!(g.ke > 0.0)) {
    fail(where, {"generator.ke", "generator.model"},
         "generator.model = \"circuit\" needs generator.ke > 0 (with "
         "generator.winding_resistance, generator.winding_inductance, generator.load_resistance) "
         "or a rated point (generator.rated_power, generator.rated_rpm, "
         "generator.rated_efficiency, generator.corner_rpm; docs/model.md §15)");
  }
}

// 10. Control (docs/model.md §17): the policy fits the PTO, and each policy's keys are given
// only with it.
void validate_control(const Config& c, const WhereMap& where) {
  const ControlConfig& k = c.control;
  const LoadPolicy p = k.policy;
  const bool linear = c.pto.type == PtoKind::linear;
  const char* pto_name = linear ? "linear" : c.pto.type == PtoKind::none ? "none" : "chain";
  const auto refuse_policy = [&](const char* why) {
    fail(where, {"control.policy", "pto.type"},
         fmt::format("control.policy = \"{}\" {} (pto.type = \"{}\")", policy_name(p), why,
                     pto_name));
  };
  if (c.pto.type == PtoKind::none && p != LoadPolicy::threshold && p != LoadPolicy::passive) {
    refuse_policy("needs a PTO to control");
  }
  if (linear && (p == LoadPolicy::table || p == LoadPolicy::mppt ||
                 p == LoadPolicy::threshold_upstroke || p == LoadPolicy::always)) {
    refuse_policy("is a policy of the chain drive's generator load");
  }
  if (c.pto.type == PtoKind::chain && (p == LoadPolicy::passive || p == LoadPolicy::mpc)) {
    refuse_policy("is a policy of the linear PTO (set pto.type = \"linear\")");
  }
  // Each policy's own keys.
  struct Own {
    const char* key;
    bool given;
    bool used;
  };
  const bool mpc = p == LoadPolicy::mpc;
  const Own own[] = {
      {"control.latch_time", k.latch_time != 0.0, p == LoadPolicy::latch},
      {"control.declutch_time", k.declutch_time != 0.0, p == LoadPolicy::declutch},
      {"control.max_force", k.max_force != 0.0, mpc},
      {"control.max_force_rate", k.max_force_rate != 0.0, mpc},
      {"control.max_position", k.max_position != 0.0, mpc},
      {"control.max_velocity", k.max_velocity != 0.0, mpc},
      {"control.efficiency", k.efficiency != 1.0, linear},
      {"control.load_table", !k.load_table.empty(), p == LoadPolicy::table},
  };
  for (const Own& o : own) {
    if (o.given && !o.used) {
      fail(where, {o.key, "control.policy"},
           fmt::format("{} is not used by control.policy = \"{}\" with pto.type = \"{}\"", o.key,
                       policy_name(p), pto_name));
    }
  }
  if (p == LoadPolicy::table && k.load_table.empty()) {
    fail(where, {"control.load_table", "control.policy"},
         "control.policy = \"table\" needs control.load_table (a CSV with columns rpm, load)");
  }
  if (k.efficiency > 1.0) {
    fail(where, {"control.efficiency"},
         fmt::format("control.efficiency = {} must be in (0, 1]", format_real(k.efficiency)));
  }
  if (mpc) {
    if (c.hydro.excitation != ExcitationModel::linear) {
      fail(where, {"control.policy", "hydro.excitation"},
           "control.policy = \"mpc\" predicts the excitation force: it needs hydro.excitation "
           "= \"linear\" (the BEM database's |X|)");
    }
    if (c.pto.damping != 0.0 || c.pto.stiffness != 0.0) {
      fail(where, {c.pto.damping != 0.0 ? "pto.damping" : "pto.stiffness", "control.policy"},
           "control.policy = \"mpc\" sets the PTO force itself: leave pto.damping and "
           "pto.stiffness at 0");
    }
    if (k.horizon < k.mpc_dt) {
      fail(where, {"control.horizon", "control.mpc_dt"},
           fmt::format("control.horizon = {} s is shorter than one prediction step "
                       "(control.mpc_dt = {} s)",
                       format_real(k.horizon), format_real(k.mpc_dt)));
    }
  }
  if (c.pto.stiffness < 0.0 && p != LoadPolicy::passive && p != LoadPolicy::threshold) {
    fail(where, {"pto.stiffness", "control.policy"},
         fmt::format("pto.stiffness = {} N/m < 0 is reactive control: it needs control.policy = "
                     "\"passive\"",
                     format_real(c.pto.stiffness)));
  }
}

}  // namespace

GeneratorCircuit generator_circuit(const Config& c) {
  const GeneratorConfig& g = c.generator;
  if (g.rated_power > 0.0) {
    return circuit_from_rated(g.rated_power, g.rated_rpm, g.rated_efficiency, g.corner_rpm,
                              g.winding_inductance, g.pole_pairs, g.load_resistance);
  }
  return {g.ke, g.pole_pairs, g.winding_resistance, g.winding_inductance, g.load_resistance};
}

// =============================================================================================
// Validation

void validate(const Config& c, const std::map<std::string, SourceLocation, std::less<>>& where) {
  // Per-key ranges (a Config may have been filled in code, not through the loaders).
  for (const Field& f : fields()) {
    if (!is_numeric(f.kind)) continue;
    const double v = f.real_get(c);
    std::string err = range_error(f, v);
    // A subnormal value (0 < |v| < 2.2e-308) is no physical quantity and overflows whatever
    // divides by it: refused for every key.
    if (err.empty() && v != 0.0 && !std::isnan(v) && !std::isnormal(v)) {
      err = fmt::format(
          "{} = {} is too close to zero (a subnormal number): give 0 or a value of "
          "magnitude at least {}",
          f.key, format_real(v), format_real(std::numeric_limits<double>::min()));
    }
    if (!err.empty()) throw ConfigError(locate(where, {f.key}), f.key, err);
  }

  // 0. Degenerate combinations: the generator puts out no more than its shaft input (eq. 10:
  // P_e / input = (60/2 pi)^2 / (K_P C_gen), docs/model.md §6), and the wave's period and
  // wavelength are numbers (a frequency so low that g T^2 / (2 pi) overflows is not a wave).
  const double efficiency = (60.0 / (2.0 * std::numbers::pi)) * (60.0 / (2.0 * std::numbers::pi)) /
                            (c.generator.power_constant * c.generator.back_torque);
  validate_generator_circuit(c, where);
  if (c.generator.model == GeneratorModel::paper && !(efficiency <= 1.0 + 1e-12)) {
    fail(where, {"generator.back_torque", "generator.power_constant"},
         fmt::format("generator.back_torque = {} N m s and generator.power_constant = {} RPM^2/W "
                     "give a generator efficiency (60/2 pi)^2/(K_P C_gen) of {}, above 1: the "
                     "electrical output would exceed the generator's shaft input (eq. 10)",
                     format_real(c.generator.back_torque), format_real(c.generator.power_constant),
                     c.generator.back_torque > 0.0 ? fmt::format("{:.4g}", efficiency)
                                                   : std::string("infinity")));
  }
  if (c.wave.type == WaveType::regular) {
    const double period = 1.0 / c.wave.frequency;
    const double wavelength = c.water.gravity * period * period / (2.0 * std::numbers::pi);
    if (!std::isnormal(period) || !std::isnormal(wavelength)) {
      fail(
          where, {"wave.frequency"},
          fmt::format("wave.frequency = {} Hz is too low: its period ({} s) and deep-water "
                      "wavelength ({} m) must be finite numbers",
                      format_real(c.wave.frequency), format_real(period), format_real(wavelength)));
    }
  }

  // 1. The buoy floats: weight + spool tension below the buoyancy of the submerged sphere (or
  // hull, docs/model.md §18).
  const auto body = validate_hull(c, where);
  const bool sphere = c.buoy.shape == hull::Shape::sphere;
  const double g = c.water.gravity;
  // (Without a chain, docs/model.md §14, there is no spool tension.)
  const double weight =
      buoy_mass(c) * g + (c.pto.type == PtoKind::chain ? c.pto.spool_tension : 0.0);
  const double R = c.buoy.radius;
  const double buoyancy = sphere ? c.water.density * g * (4.0 / 3.0) * std::numbers::pi * R * R * R
                                 : c.water.density * g * body->total_volume();
  if (!(weight < buoyancy)) {
    fail(where,
         {"buoy.mass", "pto.spool_tension", sphere ? "buoy.radius" : "buoy.shape", "water.density",
          "water.gravity"},
         fmt::format("buoy too heavy to float: weight + spool tension = {:.1f} N exceeds the "
                     "buoyancy of the fully submerged {} ({:.1f} N)",
                     weight, sphere ? "sphere" : "hull", buoyancy));
  }

  // 2. Time step: at most a tenth of the wave period, and not longer than the run.
  const double tenth = 0.1 / c.wave.frequency;
  constexpr double kRel = 1e-12;  // tolerance for values that equal the bound up to rounding
  if (c.sim.dt > tenth * (1.0 + kRel)) {
    fail(where, {"sim.dt", "wave.frequency"},
         fmt::format("sim.dt = {} s is above a tenth of the wave period ({} s)",
                     format_real(c.sim.dt), format_real(tenth)));
  }
  if (c.sim.dt > c.sim.duration) {
    fail(where, {"sim.dt", "sim.duration"},
         fmt::format("sim.dt = {} s exceeds sim.duration = {} s", format_real(c.sim.dt),
                     format_real(c.sim.duration)));
  }

  // 3. Finite depth must leave room for the buoy's excursion.
  const bool spectral = c.wave.type == WaveType::pm || c.wave.type == WaveType::jonswap;
  const double excursion = c.wave.type == WaveType::regular ? c.wave.amplitude
                           : spectral                       ? c.wave.hs
                                                            : 0.0;
  const double min_depth =
      sphere ? 2.0 * (c.buoy.radius + excursion) : body->height() + 2.0 * excursion;
  if (c.wave.depth != 0.0 && !(c.wave.depth > min_depth) && !sphere) {
    fail(where, {"wave.depth", "buoy.shape", spectral ? "wave.hs" : "wave.amplitude"},
         fmt::format("wave.depth = {} m must be 0 (deep water) or greater than the hull's "
                     "height + 2*{} = {} m",
                     format_real(c.wave.depth), spectral ? "wave.hs" : "wave.amplitude",
                     format_real(min_depth)));
  }
  if (c.wave.depth != 0.0 && !(c.wave.depth > min_depth)) {
    fail(where, {"wave.depth", "buoy.radius", spectral ? "wave.hs" : "wave.amplitude"},
         fmt::format("wave.depth = {} m must be 0 (deep water) or greater than "
                     "2*(buoy.radius + {}) = {} m",
                     format_real(c.wave.depth), spectral ? "wave.hs" : "wave.amplitude",
                     format_real(min_depth)));
  }

  // 4. Hysteresis band inside [0, L].
  if (c.control.hysteresis_rpm > c.control.threshold_rpm) {
    fail(where, {"control.hysteresis_rpm", "control.threshold_rpm"},
         fmt::format("control.hysteresis_rpm = {} RPM exceeds control.threshold_rpm = {} RPM",
                     format_real(c.control.hysteresis_rpm), format_real(c.control.threshold_rpm)));
  }

  // 5. Averaging window.
  const double end = c.sim.average_end > 0.0 ? c.sim.average_end : c.sim.duration;
  if (!(c.sim.average_start < end)) {
    fail(where, {"sim.average_start", "sim.average_end", "sim.duration"},
         fmt::format("sim.average_start = {} s must be before the end of the averaging window "
                     "({} s)",
                     format_real(c.sim.average_start), format_real(end)));
  }
  if (end > c.sim.duration) {
    fail(where, {"sim.average_end", "sim.duration"},
         fmt::format("sim.average_end = {} s exceeds sim.duration = {} s", format_real(end),
                     format_real(c.sim.duration)));
  }

  // 6. Output interval and largest step within the run.
  if (c.sim.output_dt > c.sim.duration) {
    fail(where, {"sim.output_dt", "sim.duration"},
         fmt::format("sim.output_dt = {} s exceeds sim.duration = {} s",
                     format_real(c.sim.output_dt), format_real(c.sim.duration)));
  }
  if (c.sim.max_step > c.sim.duration) {
    fail(where, {"sim.max_step", "sim.duration"},
         fmt::format("sim.max_step = {} s exceeds sim.duration = {} s", format_real(c.sim.max_step),
                     format_real(c.sim.duration)));
  }

  // 6b. Bounded time: the fewest steps the run takes (duration / dt at fixed steps, duration /
  // max_step adaptive) within the step budget.
  {
    const bool fixed = c.sim.scheme == Scheme::rk4;
    // (max_step = 0: a twentieth of the wave period, within the dt rule's bounds.)
    const double h = fixed ? c.sim.dt : c.sim.max_step;
    const double steps = c.sim.duration / h;
    if ((fixed || h > 0.0) && !(steps <= kStepBudget)) {
      fail(where, {fixed ? "sim.dt" : "sim.max_step", "sim.duration"},
           fmt::format("sim.duration / {} = {:.3g} steps exceeds the step budget of {:.0e} steps",
                       fixed ? "sim.dt" : "sim.max_step", steps, kStepBudget));
    }
  }

  // 7. Irregular seas (docs/model.md §2, IEC TS 62600-2).
  // (wave.seed, wave.components and wave.spectrum_row are whole numbers: integer keys, checked
  // with the per-key ranges above.)
  if (c.wave.gamma < 1.0 || c.wave.gamma > 20.0) {
    fail(where, {"wave.gamma"},
         fmt::format("wave.gamma = {} must be in [1, 20]", format_real(c.wave.gamma)));
  }
  if (c.wave.f_max > 0.0 && !(c.wave.f_min < c.wave.f_max)) {
    fail(where, {"wave.f_min", "wave.f_max"},
         fmt::format("wave.f_min = {} Hz must be below wave.f_max = {} Hz",
                     format_real(c.wave.f_min), format_real(c.wave.f_max)));
  }
  const std::string type_name =
      lower(find_field("wave.type")->choices.at(static_cast<std::size_t>(c.wave.type)));
  if (spectral) {
    if (c.wave.tp > 0.0 && c.wave.te > 0.0) {
      fail(where, {"wave.te", "wave.tp"},
           fmt::format("give wave.tp or wave.te, not both (got wave.tp = {} s, wave.te = {} s): "
                       "the other follows from the spectral shape",
                       format_real(c.wave.tp), format_real(c.wave.te)));
    }
    if (!(c.wave.tp > 0.0) && !(c.wave.te > 0.0)) {
      fail(where, {"wave.type", "wave.tp", "wave.te"},
           fmt::format("wave.type = \"{}\" needs wave.tp or wave.te (> 0)", type_name));
    }
    const double gamma = c.wave.type == WaveType::pm ? 1.0 : c.wave.gamma;
    const double tp = c.wave.tp > 0.0 ? c.wave.tp : c.wave.te / te_over_tp(gamma);
    const double f_hi = c.wave.f_max > 0.0 ? c.wave.f_max : auto_f_max(1.0 / tp);
    if (c.wave.f_min >= f_hi) {
      fail(where, {"wave.f_min"},
           fmt::format("wave.f_min = {} Hz must be below the highest frequency {} Hz",
                       format_real(c.wave.f_min), format_real(f_hi)));
    }
    if (c.sim.dt > 0.1 / f_hi * (1.0 + kRel)) {
      fail(where, {"sim.dt", "wave.f_max", "wave.tp", "wave.te"},
           fmt::format("sim.dt = {} s is above a tenth of the shortest synthesised wave period "
                       "({} s at {} Hz)",
                       format_real(c.sim.dt), format_real(1.0 / f_hi), format_real(f_hi)));
    }
  }
  if (c.wave.type == WaveType::spectrum && c.wave.spectrum_file.empty()) {
    fail(where, {"wave.spectrum_file", "wave.type"},
         "wave.type = \"spectrum\" needs wave.spectrum_file (an NDBC swden file)");
  }
  if (c.wave.type == WaveType::record && c.wave.record_file.empty()) {
    fail(where, {"wave.record_file", "wave.type"},
         "wave.type = \"record\" needs wave.record_file (a CSV of t, eta)");
  }

  // 8. The Cummins dynamics (docs/model.md §14): the database the options need, and the linear
  // PTO's keys only with it.
  const bool has_bem_file = !c.hydro.bem_file.empty();
  if (c.hydro.radiation == Radiation::bem && !has_bem_file) {
    fail(where, {"hydro.bem_file", "hydro.radiation"},
         "hydro.radiation = \"bem\" needs hydro.bem_file (a BEM database: .h5, .nc or .out)");
  }
  if (c.hydro.bem_body != 0.0 && !has_bem_file) {
    fail(where, {"hydro.bem_body", "hydro.bem_file"},
         fmt::format("hydro.bem_body = {:g} picks a body of a BEM database, but hydro.bem_file is "
                     "not given",
                     c.hydro.bem_body));
  }
  if (c.hydro.radiation == Radiation::hulme && has_bem_file) {
    fail(where, {"hydro.bem_file", "hydro.radiation"},
         fmt::format("hydro.bem_file = {} is given but hydro.radiation = \"hulme\": choose "
                     "hydro.radiation = \"bem\" to use the database, or leave hydro.bem_file "
                     "empty",
                     quote(c.hydro.bem_file)));
  }
  if (c.hydro.excitation != ExcitationModel::froude_krylov && !has_bem_file) {
    fail(where, {"hydro.excitation", "hydro.bem_file"},
         fmt::format(
             "hydro.excitation = \"{}\" needs a BEM database with excitation "
             "coefficients in hydro.bem_file{}",
             c.hydro.excitation == ExcitationModel::linear ? "linear" : "froude_krylov_diffraction",
             // Only Hulme's radiation is a source of coefficients without a file.
             c.hydro.radiation == Radiation::hulme ? " (hydro.radiation = \"hulme\" has none)"
                                                   : ""));
  }
  if (c.hydro.excitation == ExcitationModel::linear && !c.hydro.froude_krylov) {
    fail(where, {"hydro.froude_krylov", "hydro.excitation"},
         "hydro.froude_krylov = false has no meaning with hydro.excitation = \"linear\" (the "
         "linear excitation replaces the Froude-Krylov force)");
  }
  if (c.pto.type == PtoKind::chain) {
    for (const auto& [key, value] :
         {std::pair<std::string_view, double>{"pto.damping", c.pto.damping},
          std::pair<std::string_view, double>{"pto.stiffness", c.pto.stiffness}}) {
      if (value != 0.0) {
        fail(where, {key, "pto.type"},
             fmt::format("{} = {} is a parameter of the linear PTO, but pto.type = \"chain\" "
                         "(set pto.type = \"linear\")",
                         key, format_real(value)));
      }
    }
  }
  // 9. The compliant chain (docs/model.md §16): a chain to make compliant, and damping only with
  // a stiffness (a damper alone in series would let the chain stretch without bound).
  if (c.pto.chain_stiffness > 0.0 && c.pto.type != PtoKind::chain) {
    fail(where, {"pto.chain_stiffness", "pto.type"},
         fmt::format("pto.chain_stiffness = {} N/m is a property of the chain, but pto.type = "
                     "\"{}\" has none (set pto.type = \"chain\")",
                     format_real(c.pto.chain_stiffness),
                     c.pto.type == PtoKind::linear ? "linear" : "none"));
  }
  if (c.pto.chain_damping > 0.0 && !(c.pto.chain_stiffness > 0.0)) {
    fail(where, {"pto.chain_damping", "pto.chain_stiffness"},
         fmt::format("pto.chain_damping = {} N s/m needs a compliant chain (pto.chain_stiffness "
                     "> 0; 0 is the rigid chain, which has no stretch to damp)",
                     format_real(c.pto.chain_damping)));
  }
  validate_control(c, where);
  if (!std::isnan(c.sim.initial_z) &&
      std::abs(c.sim.initial_z) > 100.0 * (sphere ? c.buoy.radius : body->max_radius())) {
    fail(where, {"sim.initial_z"},
         fmt::format("sim.initial_z = {} m is more than 100 radii from the still water",
                     format_real(c.sim.initial_z)));
  }
}

}  // namespace wavebuoy
