// libFuzzer target for the configuration loader (include/wavebuoy/config/config.hpp).
//
// Any input must either load and build, or be rejected with wavebuoy::ConfigError. Everything
// else is a finding: another exception type (it escapes and aborts), a crash, a sanitizer report,
// a leak, a hang. A configuration that builds must also survive a round trip through
// config_to_toml (with and without comments): the text must load back and build.
//
// With WAVEBUOY_FUZZ_STRICT_ROUNDTRIP=1 in the environment the round trip must also give back
// the same configuration (compared through config_to_json).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/errors.hpp"

namespace {

bool strict_roundtrip() {
  static const bool strict = [] {
    const char* v = std::getenv("WAVEBUOY_FUZZ_STRICT_ROUNDTRIP");
    return v != nullptr && *v != '\0' && std::string_view(v) != "0";
  }();
  return strict;
}

void check_roundtrip(const wavebuoy::Config& cfg, bool with_comments) {
  const std::string text = wavebuoy::config_to_toml(cfg, with_comments);
  try {
    wavebuoy::ConfigBuilder again;
    again.load_string(text, "roundtrip");
    const wavebuoy::Config back = again.build();
    if (strict_roundtrip() && wavebuoy::config_to_json(back) != wavebuoy::config_to_json(cfg)) {
      std::fprintf(stderr, "round trip changed the configuration; config_to_toml gave:\n%s\n",
                   text.c_str());
      __builtin_trap();
    }
  } catch (const wavebuoy::ConfigError& e) {
    std::fprintf(stderr,
                 "config_to_toml(with_comments=%d) of a valid configuration does not load back:"
                 "\n%s\n--- the text was:\n%s\n",
                 with_comments ? 1 : 0, e.what(), text.c_str());
    __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);

  // 1. The input as a TOML file.
  {
    wavebuoy::ConfigBuilder b;
    bool built = false;
    wavebuoy::Config cfg;
    try {
      b.load_string(text, "fuzz");
      cfg = b.build();
      built = true;
    } catch (const wavebuoy::ConfigError&) {
      // Expected for invalid input.
    }
    if (built) {
      check_roundtrip(cfg, true);
      check_roundtrip(cfg, false);
    }
  }

  // 2. The input as a --set override ("section.key=value") on the defaults.
  {
    wavebuoy::ConfigBuilder b;
    try {
      b.apply_override(text);
      (void)b.build();
    } catch (const wavebuoy::ConfigError&) {
      // Expected for invalid input.
    }
  }
  return 0;
}
