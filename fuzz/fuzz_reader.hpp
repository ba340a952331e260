// Shared part of the libFuzzer targets of the data-file readers (fuzz_stdmet, fuzz_swden,
// fuzz_record, fuzz_tension, fuzz_experiments, fuzz_power_matrix).
//
// Each target hands the bytes to one parse_* function. The input must either parse, and then the
// result must satisfy what the reader promises (finite numbers, consistent sizes, ...), or be
// rejected with wavebuoy::ConfigError, the documented exception of every reader for bad content.
// Anything else is a finding: another exception type (it escapes and aborts), a crash, a
// sanitizer report, a leak, a hang, or a broken promise (fuzz_require traps).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "wavebuoy/errors.hpp"

namespace wavebuoy::fuzz {

inline void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "broken promise of the reader: %s\n", what);
    __builtin_trap();
  }
}

// Calls parse(text) and then check(result); ConfigError is the one accepted exception.
template <typename Parse, typename Check>
int run_reader(const std::uint8_t* data, std::size_t size, Parse&& parse, Check&& check) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    check(parse(text));
  } catch (const wavebuoy::ConfigError& e) {
    // Expected for invalid input; the message names the origin.
    require(std::string(e.what()).starts_with("fuzz"), "the message names the file");
  }
  return 0;
}

}  // namespace wavebuoy::fuzz

#define WAVEBUOY_FUZZ_REQUIRE(cond) ::wavebuoy::fuzz::require((cond), #cond)
