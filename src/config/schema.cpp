// The configuration schema: the table of every key with its accessors, the public schema
// (config_schema, find_key), per-key ranges and numeric/text access by dotted key.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "config_detail.hpp"
#include "wavebuoy/config/config.hpp"

namespace wavebuoy {
namespace config_detail {
namespace {

Field make_field(const char* section, const char* name, Kind kind, const char* unit,
                 const char* doc) {
  Field f;
  f.section = section;
  f.name = name;
  f.key = f.section + "." + f.name;
  f.kind = kind;
  f.unit = unit;
  f.doc = doc;
  return f;
}

Field real_field(const char* section, const char* name, const char* unit, Range range,
                 const char* doc, double& (*ref)(Config&), double (*get)(const Config&)) {
  Field f = make_field(section, name, Kind::real, unit, doc);
  f.range = range;
  f.real_ref = ref;
  f.real_get = get;
  return f;
}

Field integer_field(const char* section, const char* name, Range range, double max, const char* doc,
                    double& (*ref)(Config&), double (*get)(const Config&)) {
  Field f = make_field(section, name, Kind::integer, "-", doc);
  f.range = range;
  f.integer_max = max;
  f.real_ref = ref;
  f.real_get = get;
  return f;
}

Field bool_field(const char* section, const char* name, const char* doc, bool& (*ref)(Config&),
                 bool (*get)(const Config&)) {
  Field f = make_field(section, name, Kind::boolean, "-", doc);
  f.bool_ref = ref;
  f.bool_get = get;
  return f;
}

Field choice_field(const char* section, const char* name, const char* doc,
                   std::vector<std::string> choices, std::size_t (*get)(const Config&),
                   void (*set)(Config&, std::size_t)) {
  Field f = make_field(section, name, Kind::choice, "-", doc);
  f.choices = std::move(choices);
  f.choice_get = get;
  f.choice_set = set;
  return f;
}

Field text_field(const char* section, const char* name, const char* doc,
                 std::string& (*ref)(Config&), const std::string& (*get)(const Config&)) {
  Field f = make_field(section, name, Kind::text, "path", doc);
  f.text_ref = ref;
  f.text_get = get;
  return f;
}

Field points_field(const char* section, const char* name, const char* doc,
                   std::vector<std::array<double, 3>>& (*ref)(Config&),
                   const std::vector<std::array<double, 3>>& (*get)(const Config&)) {
  Field f = make_field(section, name, Kind::points, "m", doc);
  f.points_ref = ref;
  f.points_get = get;
  return f;
}

}  // namespace

// An enumerated key: its choices in the order of the enum's values.
#define WB_CHOICE(sec, nm, Enum, doc, ...)                                \
  choice_field(                                                           \
      #sec, #nm, doc, std::vector<std::string> __VA_ARGS__,               \
      [](const Config& c) { return static_cast<std::size_t>(c.sec.nm); }, \
      [](Config& c, std::size_t i) { c.sec.nm = static_cast<Enum>(i); })

#define WB_REAL(sec, nm, unit, range, doc)                                        \
  real_field(                                                                     \
      #sec, #nm, unit, range, doc, [](Config& c) -> double& { return c.sec.nm; }, \
      [](const Config& c) -> double { return c.sec.nm; })

// A whole-number key (Kind::integer), held as a double in Config; at most `max`.
#define WB_INT(sec, nm, range, max, doc)                                         \
  integer_field(                                                                 \
      #sec, #nm, range, max, doc, [](Config& c) -> double& { return c.sec.nm; }, \
      [](const Config& c) -> double { return c.sec.nm; })

const std::vector<Field>& fields() {
  static const std::vector<Field> table = [] {
    using R = Range;
    std::vector<Field> v;
    v.push_back(WB_REAL(wave, amplitude, "m", R::non_negative, "Wave amplitude A"));
    v.push_back(WB_REAL(wave, frequency, "Hz", R::positive, "Wave frequency F"));
    v.push_back(WB_REAL(wave, depth, "m", R::non_negative, "Water depth h; 0 = deep water"));
    v.push_back(WB_REAL(wave, phase, "rad", R::any,
                        "Wave phase: surface elevation eta = A sin(2 pi F t + phase)"));
    v.push_back(WB_REAL(wave, ramp, "s", R::non_negative,
                        "Start-up ramp time t_ramp of the wave amplitude; 0 = no ramp"));
    v.push_back(WB_CHOICE(
        wave, type, WaveType,
        "Sea: regular = the paper's wave (amplitude, frequency); pm = Pierson-Moskowitz / "
        "Bretschneider and jonswap = JONSWAP spectra (IEC TS 62600-2; hs with tp or te), "
        "random-phase synthesis; spectrum = a measured NDBC swden spectrum; record = a measured "
        "elevation record (CSV t, eta)",
        {"regular", "pm", "jonswap", "spectrum", "record"}));
    v.push_back(WB_REAL(wave, hs, "m", R::positive,
                        "Significant wave height Hm0 = 4 sqrt(m0) of the spectrum (pm, jonswap)"));
    v.push_back(WB_REAL(wave, tp, "s", R::non_negative,
                        "Peak period Tp of the spectrum; 0 = derived from wave.te (give one)"));
    v.push_back(WB_REAL(wave, te, "s", R::non_negative,
                        "Energy period Te = m-1/m0 of the spectrum; 0 = derived from wave.tp"));
    v.push_back(
        WB_REAL(wave, gamma, "-", R::positive,
                "JONSWAP peak enhancement factor gamma, in [1, 20] (1 = Pierson-Moskowitz)"));
    v.push_back(WB_INT(wave, seed, R::non_negative, 9007199254740992.0,  // 2^53: exact
                       "Random-phase seed: same seed, same sea"));
    v.push_back(
        WB_INT(wave, components, R::positive, 100000.0, "Number of synthesised wave components"));
    v.push_back(WB_CHOICE(
        wave, frequency_grid, FrequencyGrid,
        "Synthesis frequency grid: fixed = equal spacing over [f_min, f_max] (the sea repeats "
        "after 1/df); equal_energy = the same m0 share per component (no repetition)",
        {"fixed", "equal_energy"}));
    v.push_back(WB_REAL(wave, f_min, "Hz", R::non_negative,
                        "Lowest synthesised frequency; 0 = automatic (0.5 fp, or the file's)"));
    v.push_back(WB_REAL(wave, f_max, "Hz", R::non_negative,
                        "Highest synthesised frequency; 0 = automatic (4 fp, or the file's)"));
    v.push_back(text_field(
        "wave", "spectrum_file",
        "NDBC spectral density (swden) file for wave.type = spectrum; relative to the "
        "configuration file",
        [](Config& c) -> std::string& { return c.wave.spectrum_file; },
        [](const Config& c) -> const std::string& { return c.wave.spectrum_file; }));
    v.push_back(WB_INT(wave, spectrum_row, R::non_negative, 1e9,
                       "Which spectrum of wave.spectrum_file (0-based data row)"));
    v.push_back(text_field(
        "wave", "record_file",
        "Measured surface elevation record, CSV columns t [s], eta [m], for wave.type = record; "
        "relative to the configuration file",
        [](Config& c) -> std::string& { return c.wave.record_file; },
        [](const Config& c) -> const std::string& { return c.wave.record_file; }));
    // The sphere's texts, as before docs/model.md §18 (`wavebuoy config` prints them for every
    // configuration; buoy.shape and buoy.draft say what they mean for a hull).
    v.push_back(WB_REAL(buoy, radius, "m", R::positive, "Radius R of the spherical buoy"));
    v.back().not_for_profile = true;
    {
      Field mass = WB_REAL(buoy, mass, "kg", R::positive, "Buoy mass m");
      mass.word_ref = [](Config& c) -> bool& { return c.buoy.mass_equilibrium; };
      mass.word_get = [](const Config& c) { return c.buoy.mass_equilibrium; };
      v.push_back(std::move(mass));
    }
    {
      // docs/model.md §18 (written only when buoy.shape is not the sphere, or not the default).
      const std::size_t first = v.size();
      v.push_back(WB_CHOICE(buoy, shape, hull::Shape,
                            "Hull (docs/model.md §18): sphere = the paper's (closed forms, "
                            "buoy.radius); cylinder = flat-bottomed vertical cylinder "
                            "(buoy.radius, buoy.height); profile = piecewise-linear axisymmetric "
                            "profile (buoy.profile or buoy.profile_file; no buoy.radius). "
                            "buoy.mass may be \"equilibrium\" for any shape: rho V at "
                            "buoy.draft",
                            {"sphere", "cylinder", "profile"}));
      v.push_back(WB_REAL(buoy, height, "m", R::non_negative,
                          "Height H of the cylinder (buoy.shape = cylinder; the reference point "
                          "is its centre); 0 = not given"));
      v.push_back(points_field(
          "buoy", "profile",
          "Profile points [z, r_outer, r_inner] from the keel up (buoy.shape = profile): walls "
          "linear between points, a repeated z is a step, r_inner > 0 an annulus; z = 0 is the "
          "reference point",
          [](Config& c) -> std::vector<std::array<double, 3>>& { return c.buoy.profile; },
          [](const Config& c) -> const std::vector<std::array<double, 3>>& {
            return c.buoy.profile;
          }));
      v.push_back(text_field(
          "buoy", "profile_file",
          "Profile as a CSV file with the header z,r_outer,r_inner (buoy.shape = profile, in "
          "place of buoy.profile); relative to the configuration file",
          [](Config& c) -> std::string& { return c.buoy.profile_file; },
          [](const Config& c) -> const std::string& { return c.buoy.profile_file; }));
      v.push_back(WB_REAL(buoy, draft, "m", R::non_negative,
                          "Design draft (depth of the keel below still water) of buoy.mass = "
                          "\"equilibrium\"; 0 = not given"));
      for (std::size_t i = first; i < v.size(); ++i) v[i].hull_only = true;
    }
    v.push_back(WB_REAL(water, density, "kg/m^3", R::positive, "Water density rho"));
    v.push_back(WB_REAL(water, viscosity, "kg/(m s)", R::positive,
                        "Dynamic viscosity mu of the water (Reynolds number only)"));
    v.push_back(WB_REAL(water, gravity, "m/s^2", R::positive, "Gravitational acceleration g"));
    v.push_back(WB_REAL(hydro, drag_coefficient, "-", R::non_negative, "Drag coefficient C_d"));
    v.push_back(WB_CHOICE(
        hydro, drag_model, DragModel,
        "Drag model: absolute = drag on buoy velocity (paper); relative = on velocity relative to "
        "the water's vertical particle velocity",
        {"absolute", "relative"}));
    v.push_back(bool_field(
        "hydro", "froude_krylov", "Include the Froude-Krylov dynamic pressure force",
        [](Config& c) -> bool& { return c.hydro.froude_krylov; },
        [](const Config& c) -> bool { return c.hydro.froude_krylov; }));
    {
      Field fk = WB_CHOICE(
          hydro, fk_pressure, hull::FkPressure,
          "Incident pressure of the Froude-Krylov force (docs/model.md §18.3): axis = on the "
          "buoy's axis, the long-wave approximation (the paper's); ring = the ring average of "
          "linear theory over each horizontal circle (the J0(k r) factor)",
          {"axis", "ring"});
      fk.hull_only = true;
      v.push_back(std::move(fk));
    }
    v.push_back(WB_CHOICE(
        hydro, radiation, Radiation,
        "Radiation (docs/model.md §14): none = neglected (the paper's); hulme = Hulme's floating "
        "hemisphere of radius R; bem = the BEM database hydro.bem_file (A_inf and a state-space "
        "fit of K(t) in the Cummins equation)",
        {"none", "hulme", "bem"}));
    v.push_back(text_field(
        "hydro", "bem_file",
        "BEM database of the buoy in heave (WEC-Sim BEMIO .h5, Capytaine .nc, WAMIT .out) for "
        "hydro.radiation = bem and the linear excitation; relative to the configuration file",
        [](Config& c) -> std::string& { return c.hydro.bem_file; },
        [](const Config& c) -> const std::string& { return c.hydro.bem_file; }));
    v.push_back(WB_INT(hydro, bem_body, R::non_negative, 1e6,
                       "Which body of a multi-body hydro.bem_file (1-based, numbered as WEC-Sim "
                       "numbers them); 0 = not given: body 1, with a note saying so "
                       "(docs/model.md §14.8)"));
    v.push_back(bool_field(
        "hydro", "accept_poor_fit",
        "Use a radiation fit (docs/model.md §14.5) that misses its criteria (max|K_fit - K| / "
        "max|K| <= 0.01 and R^2 >= 0.999, as `wavebuoy hydro` reports them): without it such a "
        "fit is refused; the --json outputs carry the fit's figures either way",
        [](Config& c) -> bool& { return c.hydro.accept_poor_fit; },
        [](const Config& c) -> bool { return c.hydro.accept_poor_fit; }));
    v.push_back(WB_CHOICE(
        hydro, excitation, ExcitationModel,
        "Wave force (docs/model.md §14): froude_krylov = nonlinear Froude-Krylov on the "
        "instantaneous surface (the paper's); froude_krylov_diffraction = that plus the BEM "
        "database's linear scattering force; linear = the BEM database's excitation |X| with "
        "hydrostatics on the still water",
        {"froude_krylov", "froude_krylov_diffraction", "linear"}));
    v.push_back(WB_CHOICE(
        hydro, hydrostatics, Hydrostatics,
        "Restoring force (docs/model.md §14): nonlinear = eq. 4 on the wetted sphere (the "
        "paper's); linear = -C33 (z - z_eq) about the static equilibrium (C33 from the BEM "
        "database, else the sphere's waterplane rho g pi (R^2 - z_eq^2))",
        {"nonlinear", "linear"}));
    v.push_back(WB_REAL(pto, spool_tension, "N", R::non_negative,
                        "Spool (return spring) tension T0 on the chain"));
    v.push_back(WB_REAL(pto, sprocket_radius, "m", R::positive,
                        "Driving sprocket radius r. Transmission is G = n*GR/r"));
    v.push_back(
        WB_REAL(pto, gear_ratio, "-", R::positive,
                "Gear ratio GR from sprocket shaft to generator. Transmission is G = n*GR/r"));
    v.push_back(
        WB_REAL(pto, chain_ratio, "-", R::positive,
                "Chain velocity ratio n at the driving sprocket (the prototype's double loop "
                "gives 4)"));
    v.push_back(WB_REAL(pto, inertia, "kg m^2", R::positive,
                        "Rotational inertia I of the drivetrain on the generator shaft"));
    v.push_back(WB_REAL(pto, friction, "N m s", R::non_negative,
                        "Viscous friction coefficient beta of the drivetrain"));
    v.push_back(WB_CHOICE(
        pto, type, PtoKind,
        "Power take-off (docs/model.md §14): chain = the chain, clutches, flywheel and generator "
        "(the paper's); linear = a spring-damper to the sea bed about the static equilibrium "
        "(pto.damping, pto.stiffness); none = a free body (no chain, no T0)",
        {"chain", "linear", "none"}));
    v.push_back(WB_REAL(pto, damping, "N s/m", R::non_negative,
                        "Damping c of the linear PTO (pto.type = linear): force c z'"));
    v.push_back(WB_REAL(pto, stiffness, "N/m", R::any,
                        "Stiffness k of the linear PTO (pto.type = linear): force k (z - z_eq); "
                        "k < 0 is reactive control (C33 + k must stay > 0)"));
    {
      // docs/model.md §16: the compliant chain (written only when pto.chain_stiffness > 0).
      const std::size_t first = v.size();
      v.push_back(WB_REAL(pto, chain_stiffness, "N/m", R::non_negative,
                          "Compliant chain (docs/model.md §16): stiffness k_c of the chain between "
                          "the buoy (or the bench platform) and the sprocket; shaft side k_c/G^2 "
                          "[N m/rad]; 0 = rigid (the paper's)"));
      v.push_back(WB_REAL(pto, chain_damping, "N s/m", R::non_negative,
                          "Compliant chain (docs/model.md §16): damping c_c of the chain's "
                          "stretch; shaft side c_c/G^2 [N m s/rad]"));
      for (std::size_t i = first; i < v.size(); ++i) v[i].chain_only = true;
    }
    v.push_back(WB_REAL(generator, back_torque, "N m s", R::non_negative,
                        "Generator back-torque coefficient C_gen: load torque = C_gen * omega"));
    v.push_back(WB_REAL(generator, start_torque, "N m", R::non_negative,
                        "Generator starting torque T_start"));
    v.push_back(WB_REAL(generator, power_constant, "RPM^2/W", R::positive,
                        "Generator power constant K_P: electrical power P = RPM^2 / K_P"));
    {
      // docs/model.md §15: the circuit generator (written only when generator.model = circuit).
      const std::size_t first = v.size();
      v.push_back(WB_CHOICE(
          generator, model, GeneratorModel,
          "Generator law: paper = eq. (10) with the linear back torque C_gen omega; circuit = the "
          "permanent-magnet generator as a circuit (EMF ke omega, winding resistance and "
          "inductance, resistive load; docs/model.md §15): give generator.ke (with the winding "
          "and load keys) or a rated point (rated_power, rated_rpm, rated_efficiency and "
          "corner_rpm or winding_inductance)",
          {"paper", "circuit"}));
      v.push_back(WB_REAL(generator, ke, "V s/rad", R::non_negative,
                          "Circuit generator: EMF constant k_e (EMF = k_e omega); 0 = from the "
                          "rated point"));
      v.push_back(WB_REAL(generator, pole_pairs, "-", R::positive,
                          "Circuit generator: pole pairs p (electrical frequency p omega)"));
      v.push_back(WB_REAL(generator, winding_resistance, "ohm", R::non_negative,
                          "Circuit generator: winding resistance R_w per equivalent phase"));
      v.push_back(WB_REAL(generator, winding_inductance, "H", R::non_negative,
                          "Circuit generator: winding inductance L_w per equivalent phase"));
      v.push_back(WB_REAL(generator, load_resistance, "ohm", R::positive,
                          "Circuit generator: load resistance R_L seen through the rectifier "
                          "(switched by the relay)"));
      v.push_back(WB_REAL(generator, rated_power, "W", R::non_negative,
                          "Circuit generator rated point: electrical output; 0 = give ke"));
      v.push_back(WB_REAL(generator, rated_rpm, "RPM", R::non_negative,
                          "Circuit generator rated point: shaft speed"));
      v.push_back(WB_REAL(generator, rated_efficiency, "-", R::non_negative,
                          "Circuit generator rated point: electrical output / shaft input, in "
                          "(0, 1]"));
      v.push_back(WB_REAL(generator, corner_rpm, "RPM", R::non_negative,
                          "Circuit generator rated point: corner speed (R_w + R_L)/(p L_w) above "
                          "which the load torque falls as 1/omega; 0 = from winding_inductance"));
      for (std::size_t i = first; i < v.size(); ++i) v[i].circuit_only = true;
    }
    v.push_back(WB_REAL(control, threshold_rpm, "RPM", R::non_negative,
                        "Load-control threshold L: load on iff shaft RPM >= L (0 = always on)"));
    v.push_back(
        WB_REAL(control, hysteresis_rpm, "RPM", R::non_negative,
                "Load-control hysteresis: once on, the load goes off below L - hysteresis"));
    v.push_back(WB_CHOICE(
        control, policy, LoadPolicy,
        "Control policy (docs/model.md §17). The load relay: threshold = load on iff RPM >= L "
        "(with pto.type = linear: passive); threshold_upstroke = RPM >= L and the platform moving "
        "up (the prototype's relay; bench only); always = load always on (bench only). The buoy: "
        "passive = the linear PTO's spring-damper (pto.stiffness < 0 is reactive control); latch "
        "= hold the buoy for control.latch_time at each reversal; declutch = no PTO force for "
        "control.declutch_time after each reversal; mpc = model-predictive control of the linear "
        "PTO's force (control.horizon, control.mpc_dt, control.max_*); table = the chain drive's "
        "load fraction c(RPM) from control.load_table; mppt = the chain drive's threshold found "
        "online by perturb-and-observe (control.mppt_step, control.mppt_period)",
        {"threshold", "threshold_upstroke", "always", "passive", "latch", "declutch", "mpc",
         "table", "mppt"}));
    {
      // docs/model.md §17 (written only when control.policy is one of §17's).
      const std::size_t first = v.size();
      v.push_back(WB_REAL(control, latch_time, "s", R::non_negative,
                          "Latching (control.policy = latch): T_L, how long the buoy is held at "
                          "each reversal of its velocity"));
      v.push_back(WB_REAL(control, declutch_time, "s", R::non_negative,
                          "Declutching (control.policy = declutch): T_D, how long the PTO is "
                          "idle after each reversal of the buoy's velocity"));
      v.push_back(WB_REAL(control, dt, "s", R::non_negative,
                          "Tick of the discrete-time controllers (mpc, user-defined): the command "
                          "is held between ticks; 0 = control.mpc_dt for mpc, sim.dt for a user "
                          "controller"));
      v.push_back(WB_REAL(control, horizon, "s", R::positive, "MPC: prediction horizon"));
      v.push_back(WB_REAL(control, mpc_dt, "s", R::positive,
                          "MPC: prediction step (the force is held over each step)"));
      v.push_back(
          WB_REAL(control, max_force, "N", R::non_negative, "MPC: bound on |PTO force|; 0 = none"));
      v.push_back(WB_REAL(control, max_force_rate, "N/s", R::non_negative,
                          "MPC: bound on the PTO force's rate of change; 0 = none"));
      v.push_back(WB_REAL(control, max_position, "m", R::non_negative,
                          "MPC: bound on |z - z_eq|; 0 = none"));
      v.push_back(
          WB_REAL(control, max_velocity, "m/s", R::non_negative, "MPC: bound on |z'|; 0 = none"));
      v.push_back(WB_REAL(control, efficiency, "-", R::positive,
                          "Linear PTO: conversion efficiency eta in (0, 1], both ways: electrical "
                          "power = eta P+ - P-/eta (P+ absorbed, P- sent back into the sea)"));
      v.push_back(text_field(
          "control", "load_table",
          "Chain drive (control.policy = table): CSV with columns rpm, load of the load fraction "
          "c in [0, 1] as a function of the shaft speed (linear between rows, constant beyond); "
          "relative to the configuration file",
          [](Config& c) -> std::string& { return c.control.load_table; },
          [](const Config& c) -> const std::string& { return c.control.load_table; }));
      v.push_back(WB_REAL(control, mppt_step, "RPM", R::positive,
                          "Chain drive (control.policy = mppt): the perturb-and-observe step of "
                          "the threshold"));
      v.push_back(WB_REAL(control, mppt_period, "s", R::positive,
                          "Chain drive (control.policy = mppt): the period over which each "
                          "threshold's mean power is observed"));
      for (std::size_t i = first; i < v.size(); ++i) v[i].control_only = true;
    }
    v.push_back(WB_REAL(sim, duration, "s", R::positive, "Simulated duration T_end"));
    v.push_back(WB_REAL(sim, dt, "s", R::positive,
                        "Fixed step of the rk4 scheme (at most a tenth of the wave period)"));
    v.push_back(WB_CHOICE(
        sim, scheme, Scheme,
        "Integration scheme: rk4 = the paper's fixed-step RK4; adaptive = Dormand-Prince with "
        "every "
        "clutch/load switching instant located as an event",
        {"rk4", "adaptive"}));
    v.push_back(WB_REAL(sim, rtol, "-", R::rtol, "Relative tolerance of the adaptive scheme"));
    v.push_back(WB_REAL(sim, atol, "-", R::positive, "Absolute tolerance of the adaptive scheme"));
    v.push_back(WB_REAL(sim, max_step, "s", R::non_negative,
                        "Largest adaptive step; 0 = a twentieth of the wave period"));
    v.push_back(
        WB_REAL(sim, output_dt, "s", R::non_negative, "Time-series sampling interval; 0 = sim.dt"));
    v.push_back(WB_REAL(sim, average_start, "s", R::non_negative,
                        "Start of the time-averaging window of the mean power"));
    v.push_back(WB_REAL(sim, average_end, "s", R::non_negative,
                        "End of the time-averaging window; 0 = sim.duration"));
    v.push_back(WB_REAL(sim, initial_z, "m", R::optional,
                        "Initial height of the buoy's centre above still water; nan = the static "
                        "equilibrium"));
    v.push_back(WB_REAL(sim, initial_zdot, "m/s", R::any, "Initial vertical speed of the buoy"));
    v.push_back(WB_REAL(bench, amplitude, "m", R::positive,
                        "Bench platform amplitude a: z(t) = a sin(2 pi f t) (wavebuoy bench)"));
    v.push_back(WB_REAL(bench, frequency, "Hz", R::positive,
                        "Bench platform frequency f (wavebuoy bench; sim.dt <= a tenth of 1/f)"));
    v.push_back(WB_CHOICE(
        bench, rectifier, Rectifier,
        "Bench motion rectifier: both = two reversed one-way clutches drive the shaft on both "
        "strokes (the prototype); single = up-stroke only",
        {"both", "single"}));
    return v;
  }();
  return table;
}

#undef WB_REAL
#undef WB_INT
#undef WB_CHOICE

const std::vector<std::string>& section_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const Field& f : fields()) {
      if (std::find(v.begin(), v.end(), f.section) == v.end()) v.push_back(f.section);
    }
    return v;
  }();
  return names;
}

bool is_section(std::string_view name) {
  const auto& s = section_names();
  return std::find(s.begin(), s.end(), name) != s.end();
}

const Field* find_field(std::string_view key) {
  for (const Field& f : fields()) {
    if (f.key == key) return &f;
  }
  return nullptr;
}

std::string range_rule(Range r) {
  switch (r) {
    case Range::positive:
      return "> 0";
    case Range::non_negative:
      return ">= 0";
    case Range::rtol:
      return "in (0, 0.01]";
    case Range::optional:
      return "finite, or nan = unset";
    case Range::any:
      break;
  }
  return "";
}

std::string value_rule(const Field& f) {
  if (f.kind != Kind::integer) return range_rule(f.range);
  const char* lo = f.range == Range::positive ? "1" : f.range == Range::non_negative ? "0" : "";
  const std::string hi = integer_text(f.integer_max);
  return *lo == '\0' ? fmt::format("a whole number, at most {}", hi)
                     : fmt::format("a whole number >= {}, at most {}", lo, hi);
}

std::string integer_text(double v) {
  // Whole and within 2^63: an integer's text; anything else as a real (it fails range_error).
  if (v == std::floor(v) && std::fabs(v) < 9.2e18) {
    return fmt::format("{}", static_cast<long long>(v));
  }
  return format_real(v);
}

// The per-key range violation message for a real value, or empty if the value is valid.
std::string range_error(const Field& f, double v) {
  if (f.range == Range::optional && std::isnan(v)) return {};  // unset
  if (!std::isfinite(v)) return fmt::format("{} must be finite (got {})", f.key, format_real(v));
  if (f.kind == Kind::integer) {
    const bool low = f.range == Range::positive       ? v < 1.0
                     : f.range == Range::non_negative ? v < 0.0
                                                      : false;
    if (v != std::floor(v) || low || v > f.integer_max) {
      return fmt::format("{} = {} must be {}", f.key, format_real(v), value_rule(f));
    }
    return {};
  }
  bool ok = true;
  switch (f.range) {
    case Range::positive:
      ok = v > 0.0;
      break;
    case Range::non_negative:
      ok = v >= 0.0;
      break;
    case Range::rtol:
      ok = v > 0.0 && v <= 0.01;
      break;
    case Range::any:
    case Range::optional:
      break;
  }
  if (ok) return {};
  return fmt::format("{} must be {} (got {})", f.key, range_rule(f.range), format_real(v));
}

SourceLocation plain_location(std::string origin) {
  SourceLocation loc;
  loc.origin = std::move(origin);
  return loc;
}

std::string value_text(const Config& config, const Field& f) {
  switch (f.kind) {
    case Kind::real:
      if (f.word_get != nullptr && f.word_get(config)) return quote("equilibrium");
      return toml_real(f.real_get(config));
    case Kind::integer:
      return integer_text(f.real_get(config));
    case Kind::boolean:
      return f.bool_get(config) ? "true" : "false";
    case Kind::choice:
      return quote(f.choices.at(f.choice_get(config)));
    case Kind::text:
      return quote(f.text_get(config));
    case Kind::points: {
      std::string out = "[";
      for (const auto& p : f.points_get(config)) {
        if (out.size() > 1) out += ", ";
        out += "[" + toml_real(p[0]) + ", " + toml_real(p[1]) + ", " + toml_real(p[2]) + "]";
      }
      return out + "]";
    }
  }
  return {};
}

}  // namespace config_detail

using namespace config_detail;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

// =============================================================================================
// Schema

std::string_view kind_name(KeySpec::Kind kind) {
  switch (kind) {
    case Kind::real:
      return "real";
    case Kind::integer:
      return "integer";
    case Kind::boolean:
      return "boolean";
    case Kind::choice:
      return "choice";
    case Kind::text:
      return "text";
    case Kind::points:
      return "points";
  }
  return "unknown";
}

const std::vector<KeySpec>& config_schema() {
  static const std::vector<KeySpec> schema = [] {
    std::vector<KeySpec> out;
    out.reserve(fields().size());
    for (const Field& f : fields()) {
      KeySpec s{};
      s.kind = f.kind;  // before the strings: GCC 12 warns (maybe-uninitialized) otherwise
      s.key = f.key;
      s.unit = f.unit;
      s.doc = f.doc;
      s.choices = f.choices;
      s.min = kNaN;
      s.max = kNaN;
      if (f.kind == Kind::integer) {
        s.has_min = f.range == Range::positive || f.range == Range::non_negative;
        s.min = f.range == Range::positive ? 1.0 : s.has_min ? 0.0 : kNaN;
        s.min_inclusive = true;
        s.has_max = true;
        s.max = f.integer_max;
        s.max_inclusive = true;
      } else if (f.kind == Kind::real) {
        switch (f.range) {
          case Range::positive:
            s.has_min = true;
            s.min = 0.0;
            s.min_inclusive = false;
            break;
          case Range::non_negative:
            s.has_min = true;
            s.min = 0.0;
            s.min_inclusive = true;
            break;
          case Range::rtol:
            s.has_min = true;
            s.min = 0.0;
            s.min_inclusive = false;
            s.has_max = true;
            s.max = 0.01;
            s.max_inclusive = true;
            break;
          case Range::any:
          case Range::optional:  // unbounded (NaN = unset)
            break;
        }
      }
      out.push_back(std::move(s));
    }
    return out;
  }();
  return schema;
}

const KeySpec* find_key(std::string_view dotted_key) {
  const auto& schema = config_schema();
  for (const KeySpec& s : schema) {
    if (s.key == dotted_key) return &s;
  }
  return nullptr;
}

// =============================================================================================
// Access by key

double get_number(const Config& config, std::string_view dotted_key) {
  const Field* f = find_field(dotted_key);
  const SourceLocation loc = plain_location("get_number");
  if (f == nullptr) {
    throw ConfigError(loc, std::string(dotted_key), unknown_key_message(dotted_key));
  }
  if (!is_numeric(f->kind)) {
    throw ConfigError(loc, f->key, fmt::format("{} is not a numeric key", f->key));
  }
  return f->real_get(config);
}

void set_number(Config& config, std::string_view dotted_key, double value) {
  const Field* f = find_field(dotted_key);
  const SourceLocation loc = plain_location("set_number");
  if (f == nullptr) {
    throw ConfigError(loc, std::string(dotted_key), unknown_key_message(dotted_key));
  }
  if (!is_numeric(f->kind)) {
    throw ConfigError(loc, f->key, fmt::format("{} is not a numeric key", f->key));
  }
  const std::string err = range_error(*f, value);
  if (!err.empty()) throw ConfigError(loc, f->key, err);
  f->real_ref(config) = value;
  if (f->word_ref != nullptr) f->word_ref(config) = false;  // a number in place of the word
}

std::string get_text(const Config& config, std::string_view dotted_key) {
  const Field* f = find_field(dotted_key);
  if (f == nullptr) {
    throw ConfigError(plain_location("get_text"), std::string(dotted_key),
                      unknown_key_message(dotted_key));
  }
  return value_text(config, *f);
}

}  // namespace wavebuoy
