// docs/model.md §17.5: the chain drive's policies as settings of the model's actuators, the load
// table's reader and the perturb-and-observe controller.
#include "wavebuoy/control/chain_policy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/files.hpp"

namespace wavebuoy {

bool is_chain_policy(LoadPolicy p) {
  return p == LoadPolicy::latch || p == LoadPolicy::declutch || p == LoadPolicy::table ||
         p == LoadPolicy::mppt;
}

LoadTable parse_load_table(std::string_view text, const std::string& origin) {
  LoadTable table;
  const CsvPairEnd end = read_csv_column_pair(
      text, origin, "control.load_table", "rpm", "load", "above the previous row's",
      [&](const CsvPairRow& r) {
        if (!(r.y >= 0.0 && r.y <= 1.0)) {
          throw ConfigError(SourceLocation{origin, r.line, r.column_y}, "control.load_table",
                            fmt::format("load = {} is not a load fraction in [0, 1]", r.y));
        }
        table.rpm.push_back(r.x);
        table.load.push_back(r.y);
      });
  if (table.rpm.empty()) {
    throw ConfigError(SourceLocation{origin, end.line, 1}, "control.load_table",
                      "a load table needs at least one row");
  }
  return table;
}

LoadTable read_load_table(const std::string& path) {
  return parse_load_table(read_text_input(path, "control.load_table"), path);
}

PerturbObserve::PerturbObserve(double start_rpm, double step_rpm, double period_s)
    : threshold_(start_rpm), step_(step_rpm), period_(period_s) {}

double PerturbObserve::tick(const ChainMeasurement& m) {
  const double span = m.t - last_t_;
  const double power = span > 0.0 ? (m.electrical_energy_j - last_energy_) / span : 0.0;
  last_t_ = m.t;
  last_energy_ = m.electrical_energy_j;
  history_.emplace_back(threshold_, power);
  if (history_.size() > memory_) history_.erase(history_.begin());
  // The slope of the power against the threshold over the last periods (least squares): its sign
  // is the direction; the classic rule (reverse when the power fell) until there are three.
  if (history_.size() >= 3) {
    double lm = 0.0, pm = 0.0;
    for (const auto& [l, p] : history_) {
      lm += l;
      pm += p;
    }
    lm /= static_cast<double>(history_.size());
    pm /= static_cast<double>(history_.size());
    double cov = 0.0, var = 0.0;
    for (const auto& [l, p] : history_) {
      cov += (l - lm) * (p - pm);
      var += (l - lm) * (l - lm);
    }
    if (var > 0.0 && cov != 0.0) direction_ = cov > 0.0 ? 1.0 : -1.0;
  } else if (have_previous_ && power < previous_power_) {
    direction_ = -direction_;
  }
  previous_power_ = power;
  have_previous_ = true;
  if (threshold_ + direction_ * step_ < 0.0) direction_ = 1.0;  // keep perturbing at L = 0
  threshold_ = std::max(0.0, threshold_ + direction_ * step_);
  return threshold_;
}

ChainPolicy::ChainPolicy(const Config& config) {
  const ControlConfig& k = config.control;
  switch (k.policy) {
    case LoadPolicy::latch:
      actuators_.latch_time = k.latch_time;
      break;
    case LoadPolicy::declutch:
      actuators_.declutch_time = k.declutch_time;
      break;
    case LoadPolicy::table:
      actuators_.table = read_load_table(k.load_table);
      break;
    case LoadPolicy::mppt:
      mppt_ = std::make_unique<PerturbObserve>(k.threshold_rpm, k.mppt_step, k.mppt_period);
      actuators_.controller = mppt_.get();
      break;
    default:
      throw ConfigError(SourceLocation{"control.policy"}, "control.policy",
                        "control.policy is not one of the chain drive's policies (latch, "
                        "declutch, table, mppt)");
  }
}

LoadRelay ChainPolicy::relay(const LoadRelay& configured) const {
  return actuators_.table.empty() ? configured : LoadRelay{};
}

}  // namespace wavebuoy
