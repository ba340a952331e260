// docs/model.md §17.5: the chain drive's control policies (pto.type = "chain"): latch, declutch,
// table and mppt, as settings of the model's actuators (include/wavebuoy/model/chain_actuated.hpp).
// The control layer sits between model/ and run/: it uses model/ and config/ only.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/model/chain_actuated.hpp"

namespace wavebuoy {

// Whether `p` is one of the chain drive's policies of §17.5 (not the threshold).
bool is_chain_policy(LoadPolicy p);

// docs/model.md §17.5: the load table c(RPM) of control.load_table: a CSV with a header naming the
// columns 'rpm' and 'load' (others are ignored), at least one row, rpm strictly increasing, load
// in [0, 1], every row with the header's cells. Throws ConfigError at origin:line:column.
LoadTable parse_load_table(std::string_view text, const std::string& origin);
// The same from a file (read_text_input; errors name control.load_table).
LoadTable read_load_table(const std::string& path);

// docs/model.md §17.5: perturb and observe of the relay's threshold L. Every `period` seconds it
// takes the mean electrical power of the period just ended; when it fell against the period before,
// the direction reverses; then L moves by `step` RPM in the direction (never below 0). The first
// tick only measures and steps upward. It knows nothing of the sea state.
class PerturbObserve final : public ChainTickController {
 public:
  PerturbObserve(double start_rpm, double step_rpm, double period_s);
  [[nodiscard]] double period() const override { return period_; }
  double tick(const ChainMeasurement& m) override;
  [[nodiscard]] double threshold_rpm() const { return threshold_; }

 private:
  double threshold_, step_, period_;
  double direction_ = 1.0;
  double last_t_ = 0.0, last_energy_ = 0.0;
  double previous_power_ = 0.0;
  bool have_previous_ = false;
  std::size_t memory_ = 8;
  std::vector<std::pair<double, double>> history_;  // (L, mean power) of the last periods
};

// The actuators of a configuration's chain policy and the controller they point to (so neither
// copyable nor movable: the actuators hold its address).
class ChainPolicy {
 public:
  // Throws ConfigError for a policy that is not the chain drive's, or a bad load table.
  explicit ChainPolicy(const Config& config);
  ChainPolicy(const ChainPolicy&) = delete;
  ChainPolicy& operator=(const ChainPolicy&) = delete;
  [[nodiscard]] const ChainActuators& actuators() const { return actuators_; }
  // The relay the run starts with: the table's runs have none (threshold 0: the relay is not
  // used), the others the configuration's.
  [[nodiscard]] LoadRelay relay(const LoadRelay& configured) const;

 private:
  std::unique_ptr<PerturbObserve> mppt_;
  ChainActuators actuators_;
};

}  // namespace wavebuoy
