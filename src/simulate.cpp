// MODEL.md §5–§6: one run, its observer and its outputs.
#include "wavebuoy/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "wavebuoy/integrate.hpp"

namespace wavebuoy {

void TimeSeries::reserve(std::size_t n) {
  for (auto* v : {&t, &eta, &z, &zdot, &omega, &rpm, &tension, &power, &load}) v->reserve(n);
  mode.reserve(n);
}

void TimeSeries::push(const Sample& s) {
  t.push_back(s.t);
  eta.push_back(s.eta);
  z.push_back(s.z);
  zdot.push_back(s.v);
  omega.push_back(s.omega);
  rpm.push_back(s.rpm);
  tension.push_back(s.tension);
  power.push_back(s.power);
  load.push_back(s.load);
  mode.push_back(s.mode);
}

namespace {

// Running maximum over the solution points, refined by a parabola through three consecutive
// points of one mode when the middle one is a local maximum (the solution is smooth there).
class PeakTracker {
 public:
  void add(double t, double value, Mode mode) {
    if (n_ > 0 && (t == t2_ || mode != m2_)) n_ = 0;  // an event: the solution may jump
    t0_ = t1_;
    v0_ = v1_;
    t1_ = t2_;
    v1_ = v2_;
    t2_ = t;
    v2_ = value;
    m2_ = mode;
    if (n_ < 3) ++n_;
    if (value > peak_) peak_ = value;
    if (n_ == 3 && v1_ >= v0_ && v1_ >= v2_) refine();
  }
  void reset_history() { n_ = 0; }
  [[nodiscard]] double peak() const { return peak_; }

 private:
  // The three points of one mode have an interior maximum: the interpolating parabola's vertex.
  void refine() {
    const double h1 = t1_ - t0_, h2 = t2_ - t1_;
    if (!(h1 > 0.0 && h2 > 0.0)) return;
    const double d1 = (v1_ - v0_) / h1, d2 = (v2_ - v1_) / h2;
    const double a = (d2 - d1) / (h1 + h2);
    if (!(a < 0.0)) return;
    const double b = d1 - a * (t0_ + t1_);
    const double tv = -b / (2.0 * a);
    if (tv > t0_ && tv < t2_) peak_ = std::max(peak_, v0_ + (tv - t0_) * (d1 + a * (tv - t1_)));
  }
  double t0_ = 0.0, t1_ = 0.0, t2_ = 0.0, v0_ = 0.0, v1_ = 0.0, v2_ = 0.0;
  Mode m2_ = Mode::stuck;
  int n_ = 0;
  double peak_ = -std::numeric_limits<double>::infinity();
};

// Observer: peaks over the averaging window, the state at the window's ends, the time series.
class RunObserver {
 public:
  RunObserver(const BuoySystem& sys, double ws, double we, TimeSeries* series)
      : sys_(sys), ws_(ws), we_(we), series_(series) {}

  void point(double t, const BuoyState& x) {
    // Time per mode: the interval since the last point was spent in the mode set after it.
    if (has_last_) {
      const double a = std::max(last_t_, ws_), b = std::min(t, we_);
      if (b > a) mode_time_[static_cast<std::size_t>(interval_mode_)] += b - a;
    }
    has_last_ = true;
    last_t_ = t;
    interval_mode_ = sys_.mode();
    if (t < ws_ || t > we_) {
      tension_.reset_history();
      rpm_.reset_history();
      return;
    }
    const BuoySystem::Probe p = sys_.probe(t, x);
    const Mode mode = sys_.mode();
    tension_.add(t, p.tension, mode);
    rpm_.add(t, to_rpm(p.omega), mode);
    peak_speed_ = std::max(peak_speed_, std::abs(x[sx::v]));
  }
  void sample(double t, const BuoyState& x) {
    if (series_ != nullptr) series_->push(sys_.sample(t, x));
  }
  void mark(std::size_t i, double /*t*/, const BuoyState& x) {
    (i == 0 ? start_ : end_) = x;
    (i == 0 ? loss_start_ : loss_end_) = sys_.merge_loss();
  }
  [[nodiscard]] double mode_time(Mode m) const { return mode_time_[static_cast<std::size_t>(m)]; }
  [[nodiscard]] double merge_loss() const { return loss_end_ - loss_start_; }

  [[nodiscard]] const BuoyState& start() const { return start_; }
  [[nodiscard]] const BuoyState& end() const { return end_; }
  [[nodiscard]] double peak_tension() const { return tension_.peak(); }
  [[nodiscard]] double peak_rpm() const { return rpm_.peak(); }
  [[nodiscard]] double peak_speed() const { return peak_speed_; }

 private:
  const BuoySystem& sys_;
  double ws_, we_;
  TimeSeries* series_;
  PeakTracker tension_, rpm_;
  double peak_speed_ = 0.0;
  BuoyState start_{}, end_{};
  double loss_start_ = 0.0, loss_end_ = 0.0;
  bool has_last_ = false;
  double last_t_ = 0.0;
  Mode interval_mode_ = Mode::stuck;
  std::array<double, 4> mode_time_{};
};

}  // namespace

// MODEL.md §9.
PhysicalBounds regular_wave_bounds(const Config& c) {
  PhysicalBounds b;
  const double rho = c.water.density, g = c.water.gravity;
  const double H = 2.0 * c.wave.amplitude, T = 1.0 / c.wave.frequency;
  const double omega = 2.0 * hydro::pi * c.wave.frequency;
  const double k = wavenumber(omega, g, c.wave.depth);
  double cg = g / (2.0 * omega);  // deep water
  if (c.wave.depth > 0.0 && k * c.wave.depth < 20.0) {
    const double kh = k * c.wave.depth;
    cg = 0.5 * omega / k * (1.0 + 2.0 * kh / std::sinh(2.0 * kh));
  }
  b.energy_flux_w_per_m = rho * g * H * H / 8.0 * cg;  // deep: rho g^2 H^2 T / (32 pi)
  b.wavelength_m = 2.0 * hydro::pi / k;
  b.capture_width_bound_w = b.energy_flux_w_per_m * b.wavelength_m / (2.0 * hydro::pi);
  b.budal_bound_w = hydro::pi * rho * g * H * hydro::sphere_volume(c.buoy.radius) / (4.0 * T);
  return b;
}

Result simulate(const Config& config, const RunOptions& options) {
  // The relay policies of the prototype (MODEL.md §7) are only modelled on the bench.
  if (config.control.policy != LoadPolicy::threshold) {
    throw ConfigError(
        SourceLocation{"control.policy"}, "control.policy",
        std::string("control.policy = \"") +
            (config.control.policy == LoadPolicy::always ? "always" : "threshold_upstroke") +
            "\" is only available in bench mode (wavebuoy bench)");
  }
  BuoySystem sys(BuoyParams::from_config(config));
  BuoyState x = sys.initial_state();

  const double duration = config.sim.duration;
  const double ws = config.sim.average_start;
  const double we = config.sim.average_end > 0.0 ? config.sim.average_end : duration;
  const std::array<double, 2> marks{ws, we};

  IntegrationOptions opt;
  opt.t0 = 0.0;
  opt.t1 = duration;
  opt.dt = config.sim.dt;
  opt.rtol = config.sim.rtol;
  opt.atol = config.sim.atol;
  opt.max_step = config.sim.max_step > 0.0 ? config.sim.max_step : 0.05 / config.wave.frequency;
  opt.marks = marks;

  Result result;
  TimeSeries* series = nullptr;
  if (options.record_timeseries) {
    opt.output_dt = config.sim.output_dt > 0.0 ? config.sim.output_dt : config.sim.dt;
    result.series.reserve(static_cast<std::size_t>(duration / opt.output_dt) + 2);
    series = &result.series;
  }
  RunObserver obs(sys, ws, we, series);
  const IntegrationStats stats = config.sim.scheme == Scheme::rk4
                                     ? integrate_fixed_rk4(sys, x, opt, obs)
                                     : integrate_adaptive_events(sys, x, opt, obs);

  // MODEL.md §6 over the window [ws, we].
  const BuoyState& a = obs.start();
  const BuoyState& b = obs.end();
  auto delta = [&](std::size_t i) { return b[i] - a[i]; };
  const double span = we - ws;
  const Drivetrain& d = sys.params().drive;
  Summary& s = result.summary;
  s.scheme = config.sim.scheme == Scheme::rk4 ? "rk4" : "adaptive";
  s.window_start_s = ws;
  s.window_end_s = we;
  const double cw2 = delta(sx::q_cw2);
  s.electrical_energy_j = cw2 * rpm_per_rad_s * rpm_per_rad_s / d.power_constant;
  s.mean_electrical_power_w = s.electrical_energy_j / span;
  s.mean_generator_input_w = d.back_torque * cw2 / span;
  s.absorbed_energy_j = delta(sx::e_abs);
  s.mean_absorbed_power_w = s.absorbed_energy_j / span;
  s.peak_tension_n = obs.peak_tension();
  s.mean_tension_n = delta(sx::q_tension) / span;
  s.mean_rpm = to_rpm(delta(sx::q_w) / span);
  s.peak_rpm = obs.peak_rpm();
  s.coupled_fraction = (obs.mode_time(Mode::coupled) + obs.mode_time(Mode::sliding)) / span;
  s.stuck_fraction = obs.mode_time(Mode::stuck) / span;
  s.sliding_fraction = obs.mode_time(Mode::sliding) / span;
  s.loaded_fraction = delta(sx::q_load) / span;
  s.peak_reynolds =
      config.water.density * obs.peak_speed() * 2.0 * config.buoy.radius / config.water.viscosity;
  s.z_equilibrium_m = sys.equilibrium_z();

  EnergyBalance& e = s.energy;
  e.absorbed_j = s.absorbed_energy_j;
  e.flywheel_delta_j = 0.5 * d.inertia * (b[sx::w] * b[sx::w] - a[sx::w] * a[sx::w]);
  e.generator_j = d.back_torque * cw2;
  e.friction_j = d.friction * delta(sx::q_w2);
  e.start_torque_j = d.start_torque * delta(sx::q_w);
  e.merge_loss_j = obs.merge_loss();
  const double out =
      e.flywheel_delta_j + e.generator_j + e.friction_j + e.start_torque_j + e.merge_loss_j;
  const double scale = std::max(std::abs(e.absorbed_j), std::abs(out));
  e.residual = scale > 0.0 ? (e.absorbed_j - out) / scale : 0.0;

  s.bounds = regular_wave_bounds(config);
  s.absorbed_to_budal =
      s.bounds.budal_bound_w > 0.0 ? s.mean_absorbed_power_w / s.bounds.budal_bound_w : 0.0;
  s.steps = stats.steps;
  s.rhs_evaluations = stats.rhs_evaluations;
  s.events = sys.event_counts();
  return result;
}

}  // namespace wavebuoy
