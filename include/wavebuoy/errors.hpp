// Exception types of wavebuoy. Every error carries the context a user needs to fix it:
// a source location for configuration errors, the time and state for numerical failures.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace wavebuoy {

// Where a configuration value came from: "case.toml:3:12", "--set pto.inertia=0.2", "default".
struct SourceLocation {
  std::string origin;  // file name, "--set ..." or "default"
  int line = 0;        // 1-based; 0 when the origin has no lines
  int column = 0;      // 1-based; 0 when unknown

  [[nodiscard]] std::string str() const {
    if (line <= 0) return origin;
    return origin + ":" + std::to_string(line) + ":" + std::to_string(column);
  }
};

// Bad input: unknown key, wrong type, value out of range, inconsistent parameters.
// what() is the complete one-line message, already prefixed with the location.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(SourceLocation where, std::string key, const std::string& message)
      : std::runtime_error(where.str().empty() ? message : where.str() + ": " + message),
        where_(std::move(where)),
        key_(std::move(key)),
        message_(message) {}
  [[nodiscard]] const SourceLocation& where() const { return where_; }
  [[nodiscard]] const std::string& key() const { return key_; }
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string key_;
  std::string message_;
};

// The integration failed: NaN/Inf, a runaway state, or a switching logic that cannot settle.
// what() names the time and the state.
class NumericalError : public std::runtime_error {
 public:
  NumericalError(double t, const std::string& message) : std::runtime_error(message), t_(t) {}
  [[nodiscard]] double time() const { return t_; }

 private:
  double t_;
};

// A study was stopped before it finished (Ctrl-C, a progress callback that returned false): not
// an error of the input. Whatever was journaled is kept, to be resumed.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file could not be read or written.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace wavebuoy
