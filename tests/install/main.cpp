// Consumer of the installed wavebuoy::core through the umbrella header: builds the default (Table
// 1) configuration and writes it as TOML. Exits non-zero on any failure.
#include <exception>
#include <iostream>
#include <string>
#include <string_view>

#include <wavebuoy/wavebuoy.hpp>

int main() {
  try {
    const wavebuoy::Config config = wavebuoy::ConfigBuilder{}.build();
    const std::string toml = wavebuoy::config_to_toml(config);
    if (toml.empty() || toml.find("gear_ratio") == std::string::npos) {
      std::cerr << "config_to_toml gave an unexpected text:\n" << toml << '\n';
      return 1;
    }
    if (std::string_view(wavebuoy::version_string).empty()) {
      std::cerr << "empty wavebuoy::version_string\n";
      return 1;
    }
    std::cout << "installed wavebuoy " << wavebuoy::version_string
              << ": default config_to_toml() is " << toml.size() << " characters\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "consumer failed: " << e.what() << '\n';
    return 1;
  }
}
