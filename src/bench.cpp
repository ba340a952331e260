// MODEL.md §7: one run of the prototype bench, its summary (the outputs of §6 that apply), the
// tension-record reader and the bench reports.
#include "wavebuoy/bench.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <string_view>

#include "wavebuoy/bench_system.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/integrate.hpp"
#include "wavebuoy/io.hpp"
#include "wavebuoy/version.hpp"

namespace wavebuoy {

namespace {

std::string_view trim_view(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

std::vector<std::string_view> split_csv(std::string_view line) {
  std::vector<std::string_view> cells;
  for (;;) {
    const auto comma = line.find(',');
    cells.push_back(trim_view(line.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  return cells;
}

// Running maximum over the solution points, refined by a parabola through three consecutive
// points of one mode around a local maximum (as in simulate.cpp).
class PeakTracker {
 public:
  void add(double t, double value, Mode mode) {
    if (n_ > 0 && (t == t2_ || mode != m2_)) n_ = 0;
    t0_ = t1_;
    v0_ = v1_;
    t1_ = t2_;
    v1_ = v2_;
    t2_ = t;
    v2_ = value;
    m2_ = mode;
    if (n_ < 3) ++n_;
    peak_ = std::max(peak_, value);
    if (n_ == 3 && v1_ >= v0_ && v1_ >= v2_) refine();
  }
  void reset_history() { n_ = 0; }
  [[nodiscard]] double peak() const { return peak_; }

 private:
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
  Mode m2_ = Mode::free;
  int n_ = 0;
  double peak_ = 0.0;
};

class BenchObserver {
 public:
  BenchObserver(const BenchSystem& sys, double ws, double we, TimeSeries* series)
      : sys_(sys), ws_(ws), we_(we), series_(series) {}

  void point(double t, const BenchState& x) {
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
    const BenchSystem::Probe p = sys_.probe(t, x);
    tension_.add(t, p.tension, sys_.mode());
    rpm_.add(t, to_rpm(p.omega), sys_.mode());
  }
  void sample(double t, const BenchState& x) {
    if (series_ != nullptr) series_->push(sys_.sample(t, x));
  }
  void mark(std::size_t i, double t, const BenchState& x) {
    (i == 0 ? start_ : end_) = x;
    (i == 0 ? omega_start_ : omega_end_) = sys_.probe(t, x).omega;
    (i == 0 ? loss_start_ : loss_end_) = sys_.merge_loss();
  }
  [[nodiscard]] double mode_time(Mode m) const { return mode_time_[static_cast<std::size_t>(m)]; }
  [[nodiscard]] double merge_loss() const { return loss_end_ - loss_start_; }
  [[nodiscard]] double omega_start() const { return omega_start_; }
  [[nodiscard]] double omega_end() const { return omega_end_; }
  [[nodiscard]] const BenchState& start() const { return start_; }
  [[nodiscard]] const BenchState& end() const { return end_; }
  [[nodiscard]] double peak_tension() const { return tension_.peak(); }
  [[nodiscard]] double peak_rpm() const { return rpm_.peak(); }

 private:
  const BenchSystem& sys_;
  double ws_, we_;
  TimeSeries* series_;
  PeakTracker tension_, rpm_;
  BenchState start_{}, end_{};
  double loss_start_ = 0.0, loss_end_ = 0.0;
  double omega_start_ = 0.0, omega_end_ = 0.0;
  bool has_last_ = false;
  double last_t_ = 0.0;
  Mode interval_mode_ = Mode::free;
  std::array<double, 4> mode_time_{};
};

const char* rectifier_name(Rectifier r) {
  return r == Rectifier::both ? "both" : "single";
}

const char* policy_name(LoadPolicy p) {
  switch (p) {
    case LoadPolicy::threshold:
      return "threshold";
    case LoadPolicy::threshold_upstroke:
      return "threshold_upstroke";
    case LoadPolicy::always:
      break;
  }
  return "always";
}

}  // namespace

TensionRecord read_tension_csv(const std::string& path) {
  const std::string text = read_file(path);
  TensionRecord rec;
  const auto fail = [&](int line, const std::string& msg) -> ConfigError {
    return ConfigError(SourceLocation{path, line, 0}, "", msg);
  };
  std::size_t col_t = 0, col_T = 0, needed = 0;
  bool have_header = false;
  int line_no = 0;
  int last_line = 0;
  std::string_view rest(text);
  while (!rest.empty()) {
    const auto nl = rest.find('\n');
    const std::string_view raw = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
    ++line_no;
    if (trim_view(raw).empty()) continue;
    const std::vector<std::string_view> cells = split_csv(raw);
    if (!have_header) {
      const auto find = [&](std::string_view name) {
        return static_cast<std::size_t>(std::find(cells.begin(), cells.end(), name) -
                                        cells.begin());
      };
      col_t = find("t");
      col_T = find("tension");
      if (col_t == cells.size() || col_T == cells.size()) {
        throw fail(line_no, fmt::format("the header must name the columns 't' and 'tension' "
                                        "(missing '{}')",
                                        col_t == cells.size() ? "t" : "tension"));
      }
      needed = std::max(col_t, col_T) + 1;
      have_header = true;
      continue;
    }
    if (cells.size() < needed) {
      throw fail(line_no,
                 fmt::format("expected at least {} columns, got {}", needed, cells.size()));
    }
    const auto number = [&](std::size_t col, const char* name) {
      const std::string_view cell = cells[col];
      double v = 0.0;
      const auto res = std::from_chars(cell.data(), cell.data() + cell.size(), v);
      if (res.ec != std::errc() || res.ptr != cell.data() + cell.size()) {
        throw fail(line_no, fmt::format("column '{}': '{}' is not a number", name, cell));
      }
      if (!std::isfinite(v)) {
        throw fail(line_no, fmt::format("column '{}': value '{}' is not finite", name, cell));
      }
      return v;
    };
    const double t = number(col_t, "t");
    const double T = number(col_T, "tension");
    if (!rec.t.empty() && !(t > rec.t.back())) {
      throw fail(line_no, fmt::format("t = {} is not after the previous sample (t = {}): t must be "
                                      "strictly increasing",
                                      t, rec.t.back()));
    }
    rec.t.push_back(t);
    rec.tension.push_back(T);
    last_line = line_no;
  }
  if (!have_header) throw fail(std::max(line_no, 1), "empty file: expected a header 't,tension'");
  if (rec.t.size() < 2) {
    throw fail(std::max(last_line, line_no),
               fmt::format("a tension record needs at least 2 samples (got {})", rec.t.size()));
  }
  return rec;
}

void validate_bench(const Config& config, const SourceLocation& dt_where) {
  const double tenth = 0.1 / config.bench.frequency;
  if (config.sim.dt > tenth * (1.0 + 1e-12)) {
    throw ConfigError(dt_where, "sim.dt",
                      fmt::format("sim.dt = {:g} s is above a tenth of the bench period ({:g} s)",
                                  config.sim.dt, tenth));
  }
}

Result run_bench(const Config& config, const BenchOptions& options) {
  const TensionRecord* rec = options.tension_input;
  validate_bench(config);
  if (rec != nullptr && (rec->t.size() < 2 || rec->t.size() != rec->tension.size())) {
    throw ConfigError(SourceLocation{"tension input"}, "",
                      "a tension record needs at least 2 samples of t and tension");
  }
  double duration = config.sim.duration;
  if (rec != nullptr) duration = std::min(duration, rec->t.back());
  if (!(duration > 0.0)) {
    throw ConfigError(SourceLocation{"tension input"}, "",
                      fmt::format("the tension record ends at t = {:g} s, before the run starts",
                                  rec != nullptr ? rec->t.back() : 0.0));
  }
  const double ws = config.sim.average_start;
  const double we =
      std::min(config.sim.average_end > 0.0 ? config.sim.average_end : duration, duration);
  if (!(ws < we)) {
    throw ConfigError(SourceLocation{"sim.average_start"}, "sim.average_start",
                      fmt::format("the averaging window [{:g}, {:g}] s is empty (the run ends at "
                                  "{:g} s)",
                                  ws, we, duration));
  }
  const std::array<double, 2> marks{ws, we};

  BenchSystem sys(BenchParams::from_config(config), rec);
  BenchState x = sys.initial_state();

  IntegrationOptions opt;
  opt.t0 = 0.0;
  opt.t1 = duration;
  opt.dt = std::min(config.sim.dt, duration);
  opt.rtol = config.sim.rtol;
  opt.atol = config.sim.atol;
  // The prescribed motion leaves the error estimate little to act on (the integrals of §6 carry
  // the tolerance), so the default largest step is a hundredth of the platform period: the energy
  // balance then closes to ~1e-10 at rtol = 1e-6 (a twentieth gives ~3e-7).
  opt.max_step = config.sim.max_step > 0.0 ? config.sim.max_step : 0.01 / config.bench.frequency;
  opt.marks = marks;

  Result result;
  TimeSeries* series = nullptr;
  if (options.record_timeseries) {
    opt.output_dt = config.sim.output_dt > 0.0 ? config.sim.output_dt : config.sim.dt;
    result.series.reserve(static_cast<std::size_t>(duration / opt.output_dt) + 2);
    series = &result.series;
  }
  BenchObserver obs(sys, ws, we, series);
  const IntegrationStats stats = config.sim.scheme == Scheme::rk4
                                     ? integrate_fixed_rk4(sys, x, opt, obs)
                                     : integrate_adaptive_events(sys, x, opt, obs);

  const BenchState& a = obs.start();
  const BenchState& b = obs.end();
  auto delta = [&](std::size_t i) { return b[i] - a[i]; };
  const double span = we - ws;
  const Drivetrain& d = sys.params().drive;
  Summary& s = result.summary;
  s.scheme = config.sim.scheme == Scheme::rk4 ? "rk4" : "adaptive";
  s.window_start_s = ws;
  s.window_end_s = we;
  const double cw2 = delta(bx::q_cw2);
  s.electrical_energy_j = cw2 * rpm_per_rad_s * rpm_per_rad_s / d.power_constant;
  s.mean_electrical_power_w = s.electrical_energy_j / span;
  s.mean_generator_input_w = d.back_torque * cw2 / span;
  s.absorbed_energy_j = delta(bx::e_abs);
  s.mean_absorbed_power_w = s.absorbed_energy_j / span;
  s.peak_tension_n = obs.peak_tension();
  s.mean_tension_n = delta(bx::q_tension) / span;
  s.mean_rpm = to_rpm(delta(bx::q_w) / span);
  s.peak_rpm = obs.peak_rpm();
  s.coupled_fraction = obs.mode_time(Mode::coupled) / span;
  s.loaded_fraction = delta(bx::q_load) / span;

  EnergyBalance& e = s.energy;
  e.absorbed_j = s.absorbed_energy_j;
  e.flywheel_delta_j =
      0.5 * d.inertia * (obs.omega_end() * obs.omega_end() - obs.omega_start() * obs.omega_start());
  e.generator_j = d.back_torque * cw2;
  e.friction_j = d.friction * delta(bx::q_w2);
  e.start_torque_j = d.start_torque * delta(bx::q_w);
  e.merge_loss_j = obs.merge_loss();
  const double out =
      e.flywheel_delta_j + e.generator_j + e.friction_j + e.start_torque_j + e.merge_loss_j;
  const double scale = std::max(std::abs(e.absorbed_j), std::abs(out));
  e.residual = scale > 0.0 ? (e.absorbed_j - out) / scale : 0.0;

  s.steps = stats.steps;
  s.rhs_evaluations = stats.rhs_evaluations;
  s.events = sys.event_counts();
  return result;
}

nlohmann::json bench_summary_to_json(const Summary& s, const Config& config) {
  nlohmann::json j;
  j["version"] = version_string;
  j["scheme"] = s.scheme;
  j["window_s"] = {s.window_start_s, s.window_end_s};
  j["mean_electrical_power_w"] = s.mean_electrical_power_w;
  j["electrical_energy_j"] = s.electrical_energy_j;
  j["mean_generator_input_w"] = s.mean_generator_input_w;
  j["absorbed_energy_j"] = s.absorbed_energy_j;
  j["mean_absorbed_power_w"] = s.mean_absorbed_power_w;
  j["peak_tension_n"] = s.peak_tension_n;
  j["mean_tension_n"] = s.mean_tension_n;
  j["mean_rpm"] = s.mean_rpm;
  j["peak_rpm"] = s.peak_rpm;
  j["coupled_fraction"] = s.coupled_fraction;
  j["loaded_fraction"] = s.loaded_fraction;
  j["energy_balance_residual"] = s.energy.residual;
  j["energy_balance"] = {{"absorbed_j", s.energy.absorbed_j},
                         {"flywheel_delta_j", s.energy.flywheel_delta_j},
                         {"generator_j", s.energy.generator_j},
                         {"friction_j", s.energy.friction_j},
                         {"start_torque_j", s.energy.start_torque_j},
                         {"merge_loss_j", s.energy.merge_loss_j},
                         {"residual", s.energy.residual}};
  j["steps"] = s.steps;
  j["rhs_evaluations"] = s.rhs_evaluations;
  nlohmann::json ev = nlohmann::json::object();
  for (std::size_t i = 0; i < event_kind_count; ++i) {
    ev[event_name(static_cast<EventKind>(i))] = s.events[i];
  }
  j["events"] = ev;
  j["bench"] = {{"amplitude_m", config.bench.amplitude},
                {"frequency_hz", config.bench.frequency},
                {"rectifier", rectifier_name(config.bench.rectifier)},
                {"policy", policy_name(config.control.policy)}};
  j["config"] = config_to_json(config);
  return j;
}

std::string bench_summary_to_text(const Summary& s, const Config& c) {
  fmt::memory_buffer o;
  auto out = std::back_inserter(o);
  const char* scheme = s.scheme == "rk4" ? "fixed-step RK4" : "adaptive Dormand-Prince 5(4)";
  fmt::format_to(out, "wavebuoy {} bench (MODEL.md §7) | {} | window {:g}-{:g} s", version_string,
                 scheme, s.window_start_s, s.window_end_s);
  if (c.sim.scheme == Scheme::rk4) fmt::format_to(out, " | dt {:g} s", c.sim.dt);
  fmt::format_to(out,
                 "\nplatform a = {:g} m, f = {:g} Hz, rectifier {} | I = {:g} kg m^2, "
                 "G = {:g} rad/m | relay {}, L = {:g} RPM\n\n",
                 c.bench.amplitude, c.bench.frequency, rectifier_name(c.bench.rectifier),
                 c.pto.inertia,
                 transmission(c.pto.chain_ratio, c.pto.gear_ratio, c.pto.sprocket_radius),
                 policy_name(c.control.policy), c.control.threshold_rpm);
  fmt::format_to(out, "  mean electrical power      {:10.2f} W     (eq. 10; {:.0f} J)\n",
                 s.mean_electrical_power_w, s.electrical_energy_j);
  fmt::format_to(out, "  mean generator input       {:10.2f} W\n", s.mean_generator_input_w);
  fmt::format_to(out, "  absorbed by drivetrain     {:10.1f} J     (mean {:.2f} W)\n",
                 s.absorbed_energy_j, s.mean_absorbed_power_w);
  fmt::format_to(out, "  cable tension              {:10.1f} N peak, {:.1f} N mean\n",
                 s.peak_tension_n, s.mean_tension_n);
  fmt::format_to(out, "  shaft speed                {:10.1f} RPM mean, {:.1f} RPM peak\n",
                 s.mean_rpm, s.peak_rpm);
  fmt::format_to(out, "  time coupled / loaded      {:9.1f} % / {:.1f} %\n",
                 100.0 * s.coupled_fraction, 100.0 * s.loaded_fraction);
  fmt::format_to(out, "  energy-balance residual    {:10.2e}   (MODEL.md §6)\n", s.energy.residual);
  fmt::format_to(out, "\n  events:");
  for (std::size_t i = 0; i < event_kind_count; ++i) {
    if (s.events[i] > 0) {
      fmt::format_to(out, " {} {}", event_name(static_cast<EventKind>(i)), s.events[i]);
    }
  }
  fmt::format_to(out, "\n  steps {}, right-hand-side evaluations {}\n", s.steps, s.rhs_evaluations);
  return fmt::to_string(o);
}

}  // namespace wavebuoy
