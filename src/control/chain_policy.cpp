// docs/model.md §17.5: the chain drive's policies as settings of the model's actuators, the load
// table's reader and the perturb-and-observe controller.
#include "wavebuoy/control/chain_policy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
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
  const auto fail = [&](int line, const std::string& msg, int column = 1) -> ConfigError {
    return ConfigError(SourceLocation{origin, line, column}, "control.load_table", msg);
  };
  std::size_t col_rpm = 0, col_load = 0, needed = 0;
  bool have_header = false;
  int line_no = 0;
  std::string_view rest = without_bom(text);
  while (!rest.empty()) {
    const auto nl = rest.find('\n');
    const std::string_view raw = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
    ++line_no;
    // A blank line is whitespace only (a line '""' is a row of one empty cell).
    if (raw.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    const std::vector<std::string_view> cells = split_csv_cells(raw);
    if (!have_header) {
      const auto find = [&](std::string_view name) {
        return static_cast<std::size_t>(std::find(cells.begin(), cells.end(), name) -
                                        cells.begin());
      };
      col_rpm = find("rpm");
      col_load = find("load");
      if (col_rpm == cells.size() || col_load == cells.size()) {
        throw fail(line_no, fmt::format("the header must name the columns 'rpm' and 'load' "
                                        "(missing '{}')",
                                        col_rpm == cells.size() ? "rpm" : "load"));
      }
      needed = cells.size();
      have_header = true;
      continue;
    }
    if (cells.size() != needed) {
      throw fail(
          line_no, fmt::format("expected {} cells as in the header, got {}", needed, cells.size()),
          cells.size() > needed ? static_cast<int>(cells[needed].data() - raw.data()) + 1 : 1);
    }
    const auto column_of = [&](std::size_t col) {
      return static_cast<int>(cells[col].data() - raw.data()) + 1;
    };
    const auto number = [&](std::size_t col, const char* name) {
      const std::string_view cell = cells[col];
      double v = 0.0;
      const auto res = std::from_chars(cell.data(), cell.data() + cell.size(), v);
      if (res.ec != std::errc() || res.ptr != cell.data() + cell.size()) {
        throw fail(line_no, fmt::format("column '{}': '{}' is not a number", name, cell),
                   column_of(col));
      }
      if (!std::isfinite(v)) {
        throw fail(line_no, fmt::format("column '{}': value '{}' is not finite", name, cell),
                   column_of(col));
      }
      return v;
    };
    const double rpm = number(col_rpm, "rpm");
    const double load = number(col_load, "load");
    if (!table.rpm.empty() && !(rpm > table.rpm.back())) {
      throw fail(line_no,
                 fmt::format("rpm = {} is not above the previous row's (rpm = {}): rpm must be "
                             "strictly increasing",
                             rpm, table.rpm.back()),
                 column_of(col_rpm));
    }
    if (!(load >= 0.0 && load <= 1.0)) {
      throw fail(line_no, fmt::format("load = {} is not a load fraction in [0, 1]", load),
                 column_of(col_load));
    }
    table.rpm.push_back(rpm);
    table.load.push_back(load);
  }
  if (!have_header) throw fail(std::max(line_no, 1), "empty file: expected a header 'rpm,load'");
  if (table.rpm.empty()) throw fail(line_no, "a load table needs at least one row");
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
