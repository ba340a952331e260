// Consumer of the installed wavebuoy::model alone (no optimizer libraries): runs the paper's
// Table 1 case and checks its mean electrical power. Exits non-zero on any failure.
#include <cmath>
#include <exception>
#include <iostream>

#include <wavebuoy/config/config.hpp>
#include <wavebuoy/run/simulate.hpp>

int main() {
  try {
    const wavebuoy::Config config = wavebuoy::ConfigBuilder{}.build();
    const wavebuoy::Result r = wavebuoy::simulate(config);
    const double p = r.summary.mean_electrical_power_w;
    if (!(std::abs(p - 582.11) < 0.01)) {
      std::cerr << "Table 1 gave " << p << " W, expected 582.11 W\n";
      return 1;
    }
    std::cout << "installed wavebuoy::model: Table 1 mean electrical power " << p << " W\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "model consumer failed: " << e.what() << '\n';
    return 1;
  }
}
