// docs/model.md §18: the hull of a configuration (buoy.shape, buoy.height, buoy.profile,
// buoy.profile_file) and the mass buoy.mass = "equilibrium".
#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/io/files.hpp"

namespace wavebuoy {

namespace {

constexpr const char* kFileKey = "buoy.profile_file";

// The number of the point in a hull::validate message ("profile point 3: ..."), or 0.
std::size_t point_of(const std::string& message) {
  const std::string prefix = "profile point ";
  if (message.rfind(prefix, 0) != 0) return 0;
  std::size_t n = 0;
  const char* b = message.data() + prefix.size();
  const auto res = std::from_chars(b, message.data() + message.size(), n);
  return res.ec == std::errc() ? n : 0;
}

}  // namespace

hull::Profile parse_profile_csv(std::string_view text, const std::string& origin) {
  const auto fail = [&](int line, const std::string& msg, int column = 1) -> ConfigError {
    return ConfigError(SourceLocation{origin, line, column}, kFileKey, msg);
  };
  static constexpr const char* kNames[3] = {"z", "r_outer", "r_inner"};
  std::size_t col[3] = {0, 0, 0};
  std::size_t needed = 0;
  bool have_header = false;
  int line = 0;
  hull::Profile profile;
  std::vector<int> lines;
  std::string_view rest = without_bom(text);
  while (!rest.empty()) {
    const auto nl = rest.find('\n');
    const std::string_view raw = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
    ++line;
    if (raw.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    const std::vector<std::string_view> cells = split_csv_cells(raw);
    if (!have_header) {
      for (std::size_t k = 0; k < 3; ++k) {
        col[k] = static_cast<std::size_t>(std::find(cells.begin(), cells.end(), kNames[k]) -
                                          cells.begin());
        if (col[k] == cells.size()) {
          throw fail(line, fmt::format("the header must name the columns 'z', 'r_outer' and "
                                       "'r_inner' (missing '{}')",
                                       kNames[k]));
        }
      }
      needed = cells.size();
      have_header = true;
      continue;
    }
    if (cells.size() != needed) {
      throw fail(
          line, fmt::format("expected {} cells as in the header, got {}", needed, cells.size()),
          cells.size() > needed ? static_cast<int>(cells[needed].data() - raw.data()) + 1 : 1);
    }
    double v[3] = {0.0, 0.0, 0.0};
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string_view cell = cells[col[k]];
      const int column = static_cast<int>(cell.data() - raw.data()) + 1;
      const auto res = std::from_chars(cell.data(), cell.data() + cell.size(), v[k]);
      if (res.ec != std::errc() || res.ptr != cell.data() + cell.size()) {
        throw fail(line, fmt::format("column '{}': '{}' is not a number", kNames[k], cell), column);
      }
      if (!std::isfinite(v[k])) {
        throw fail(line, fmt::format("column '{}': value '{}' is not finite", kNames[k], cell),
                   column);
      }
    }
    profile.points.push_back({v[0], v[1], v[2]});
    lines.push_back(line);
  }
  if (!have_header)
    throw fail(std::max(line, 1), "empty file: expected a header 'z,r_outer,r_inner'");
  try {
    hull::validate(profile);
  } catch (const std::invalid_argument& e) {
    const std::size_t n = point_of(e.what());
    const int at = n >= 1 && n <= lines.size() ? lines[n - 1] : line;
    throw fail(at, e.what());
  }
  return profile;
}

hull::Profile buoy_profile(const Config& c) {
  switch (c.buoy.shape) {
    case hull::Shape::sphere:
      return {};
    case hull::Shape::cylinder:
      return {
          {{-0.5 * c.buoy.height, c.buoy.radius, 0.0}, {0.5 * c.buoy.height, c.buoy.radius, 0.0}}};
    case hull::Shape::profile:
      break;
  }
  if (!c.buoy.profile_file.empty()) {
    return parse_profile_csv(read_text_input(c.buoy.profile_file, kFileKey), c.buoy.profile_file);
  }
  hull::Profile p;
  for (const auto& row : c.buoy.profile) p.points.push_back({row[0], row[1], row[2]});
  return p;
}

std::shared_ptr<const hull::Hull> buoy_hull(const Config& c) {
  try {
    switch (c.buoy.shape) {
      case hull::Shape::sphere:
        return std::make_shared<const hull::Hull>(hull::Hull::sphere(c.buoy.radius));
      case hull::Shape::cylinder:
        return std::make_shared<const hull::Hull>(
            hull::Hull::cylinder(c.buoy.radius, c.buoy.height));
      case hull::Shape::profile:
        return std::make_shared<const hull::Hull>(hull::Hull::profile(buoy_profile(c)));
    }
  } catch (const std::invalid_argument& e) {
    const char* key = c.buoy.shape == hull::Shape::cylinder ? "buoy.height" : "buoy.profile";
    throw ConfigError(SourceLocation{"buoy", 0, 0}, key, fmt::format("{}: {}", key, e.what()));
  }
  return nullptr;
}

double buoy_width(const Config& c) {
  if (c.buoy.shape == hull::Shape::sphere) return 2.0 * c.buoy.radius;
  return 2.0 * buoy_hull(c)->max_radius();
}

double buoy_mass(const Config& c) {
  if (!c.buoy.mass_equilibrium) return c.buoy.mass;
  const auto h = buoy_hull(c);
  try {
    return h->equilibrium_mass(c.water.density, c.buoy.draft);
  } catch (const std::domain_error& e) {
    throw ConfigError(SourceLocation{"buoy", 0, 0}, "buoy.draft",
                      fmt::format("buoy.mass = \"equilibrium\": {}", e.what()));
  }
}

}  // namespace wavebuoy
