// "Did you mean" suggestions for unknown keys and sections (edit distance over the schema).
#include <algorithm>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "config_detail.hpp"
#include "wavebuoy/config/config.hpp"

namespace wavebuoy {
namespace config_detail {
namespace {

// Optimal string alignment distance (Levenshtein plus adjacent transpositions), case-insensitive.
std::size_t edit_distance(std::string_view a_in, std::string_view b_in) {
  const std::string a = lower(a_in);
  const std::string b = lower(b_in);
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

}  // namespace

// The nearest dotted key and its distance score.
std::pair<std::string, std::size_t> nearest_key(std::string_view unknown) {
  // No key is longer than 64 characters: a longer input (garbage) is compared by its start only,
  // which keeps the quadratic edit distance cheap.
  const std::string in = trim(unknown.substr(0, 64));
  const auto dot = in.find('.');
  const std::string in_section = dot == std::string::npos ? std::string() : in.substr(0, dot);
  const std::string in_field = dot == std::string::npos ? in : in.substr(dot + 1);
  std::string best;
  std::size_t best_score = std::numeric_limits<std::size_t>::max();
  // On a tie, a key every run uses beats one of a special case (the circuit generator, the
  // compliant chain, a §17 control policy): "dt" is sim.dt rather than control.dt.
  bool best_special = false;
  for (const Field& f : fields()) {
    std::size_t score = edit_distance(in, f.key);
    const std::size_t penalty = (in_section.empty() || lower(in_section) == f.section) ? 0 : 1;
    score = std::min(score, edit_distance(in_field, f.name) + penalty);
    const bool special = f.circuit_only || f.chain_only || f.control_only;
    if (score < best_score || (score == best_score && best_special && !special)) {
      best_score = score;
      best = f.key;
      best_special = special;
    }
  }
  return {best, best_score};
}

std::string unknown_key_message(std::string_view key) {
  return fmt::format("unknown key '{}' (did you mean '{}'?)", key, suggest_key(key));
}

std::string unknown_section_message(std::string_view name) {
  std::string best_section;
  std::size_t best = std::numeric_limits<std::size_t>::max();
  const std::string lname = lower(name);
  for (const std::string& s : section_names()) {
    std::size_t d = edit_distance(name, s);
    // "simulation" for "sim", "waves" for "wave": a prefix counts as one edit.
    if (lname.size() > s.size() ? lname.starts_with(s) : s.starts_with(lname)) {
      d = std::min<std::size_t>(d, 1);
    }
    if (d < best) {
      best = d;
      best_section = s;
    }
  }
  const auto [key, key_score] = nearest_key(name);
  const std::string& suggestion = key_score < best ? key : best_section;
  return fmt::format("unknown section '{}' (did you mean '{}'?)", name, suggestion);
}

}  // namespace config_detail

std::string suggest_key(std::string_view unknown_key) {
  return config_detail::nearest_key(unknown_key).first;
}

}  // namespace wavebuoy
