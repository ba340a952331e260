// NOAA NDBC stdmet and swden readers, and the IEC TS 62600-100 scatter table.
#include "wavebuoy/sea/ndbc.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <string_view>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/files.hpp"

namespace wavebuoy {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string_view> split_ws(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t b = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > b) out.push_back(line.substr(b, i - b));
  }
  return out;
}

bool to_double(std::string_view s, double& v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size() && !s.empty();
}

// Calls f(line_number, line) for each line.
template <typename F>
void for_each_line(std::string_view text, F&& f) {
  std::size_t pos = 0;
  int n = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string::npos ? text.size() : nl;
    f(++n, std::string_view(text.data() + pos, end - pos));
    pos = end + 1;
  }
}

bool is_header(std::string_view first_token) {
  return !first_token.empty() &&
         (first_token.front() == '#' || std::isalpha(static_cast<unsigned char>(first_token[0])));
}

std::string upper_name(std::string_view token) {
  std::string s(token);
  if (!s.empty() && s.front() == '#') s.erase(0, 1);
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// The location of a token of `line` (a view into it): file:line:column of its first character.
SourceLocation cell_at(const std::string& origin, int n, std::string_view line,
                       std::string_view token) {
  return SourceLocation{origin, n, static_cast<int>(token.data() - line.data()) + 1};
}

// One whole number of a time field in [lo, hi].
int time_field(std::string_view s, const SourceLocation& where, std::string_view what, int lo,
               int hi) {
  double v = 0.0;
  if (!to_double(s, v) || !std::isfinite(v) || v != std::floor(v) || std::abs(v) > 1e6) {
    throw ConfigError(
        where, "",
        fmt::format("bad {} field '{}' (expected a whole number)", what, std::string(s)));
  }
  if (v < lo || v > hi) {
    throw ConfigError(where, "",
                      fmt::format("{} {} is outside {}..{}", what, std::string(s), lo, hi));
  }
  return static_cast<int>(v);
}

// The time stamps of a file, each checked (every field in its range) and unique.
class TimeStamps {
 public:
  explicit TimeStamps(const std::string& origin) : origin_(origin) {}
  // The time of line n from the tokens at the given columns (minute < 0: none).
  NdbcTime read(int n, std::string_view line, const std::vector<std::string_view>& tok,
                std::size_t year, std::size_t month, std::size_t day, std::size_t hour,
                std::ptrdiff_t minute) {
    const auto at = [&](std::size_t i) { return cell_at(origin_, n, line, tok[i]); };
    NdbcTime t;
    t.year = time_field(tok[year], at(year), "year", 0, 9999);
    if (t.year < 100) t.year += 1900;  // two-digit years of the old files
    t.month = time_field(tok[month], at(month), "month", 1, 12);
    t.day = time_field(tok[day], at(day), "day", 1, 31);
    t.hour = time_field(tok[hour], at(hour), "hour", 0, 23);
    if (minute >= 0) {
      const auto m = static_cast<std::size_t>(minute);
      t.minute = time_field(tok[m], at(m), "minute", 0, 59);
    }
    const long long key =
        (((static_cast<long long>(t.year) * 13 + t.month) * 32 + t.day) * 24 + t.hour) * 60 +
        t.minute;
    const auto [it, fresh] = seen_.emplace(key, n);
    if (!fresh) {
      throw ConfigError(at(year), "",
                        fmt::format("duplicate time stamp {:04}-{:02}-{:02} {:02}:{:02} (first at "
                                    "line {})",
                                    t.year, t.month, t.day, t.hour, t.minute, it->second));
    }
    return t;
  }

 private:
  const std::string& origin_;
  std::map<long long, int> seen_;
};

// NDBC missing-value codes: MM (realtime), 99 / 99.0 / 99.00 / 999 / 9999 (historical). A
// negative or non-finite number is an error.
double wave_value(std::string_view s, const SourceLocation& where, std::string_view column) {
  if (s == "MM") return kNaN;
  double v = 0.0;
  if (!to_double(s, v) || !std::isfinite(v)) {
    throw ConfigError(where, "",
                      fmt::format("bad {} value '{}' (expected a number or MM)",
                                  std::string(column), std::string(s)));
  }
  if (v < 0.0) {
    throw ConfigError(where, "",
                      fmt::format("negative {} value {} (missing values are 99, 999, 9999 or MM)",
                                  std::string(column), std::string(s)));
  }
  return v >= 99.0 ? kNaN : v;
}

}  // namespace

std::size_t StdmetData::valid_waves() const {
  return static_cast<std::size_t>(std::count_if(records.begin(), records.end(), [](const auto& r) {
    return std::isfinite(r.wvht) && std::isfinite(r.dpd) && std::isfinite(r.apd);
  }));
}

StdmetData parse_stdmet(const std::string& input, const std::string& origin) {
  const std::string_view text = without_bom(input);
  StdmetData data;
  data.origin = origin;
  int c_year = -1, c_month = -1, c_day = -1, c_hour = -1, c_minute = -1;
  int c_wvht = -1, c_dpd = -1, c_apd = -1;
  std::size_t columns = 0;
  bool have_header = false;
  TimeStamps stamps(origin);
  for_each_line(text, [&](int n, std::string_view line) {
    const auto tok = split_ws(line);
    if (tok.empty()) return;
    const SourceLocation where = cell_at(origin, n, line, tok.front());
    if (is_header(tok.front())) {
      if (have_header) return;  // the units line ("#yr mo dy hr mn ...")
      have_header = true;
      columns = tok.size();
      for (std::size_t i = 0; i < tok.size(); ++i) {
        const std::string name = upper_name(tok[i]);
        const int idx = static_cast<int>(i);
        if (name == "YY" || name == "YYYY") c_year = idx;
        if (name == "MM" && c_month < 0) c_month = idx;
        if (name == "DD") c_day = idx;
        if (name == "HH" && c_hour < 0) c_hour = idx;
        if (name == "MN" || (name == "MM" && c_month >= 0 && idx > c_month)) c_minute = idx;
        if (name == "WVHT") c_wvht = idx;
        if (name == "DPD") c_dpd = idx;
        if (name == "APD") c_apd = idx;
      }
      if (c_year < 0 || c_month < 0 || c_day < 0 || c_hour < 0 || c_wvht < 0 || c_dpd < 0 ||
          c_apd < 0) {
        throw ConfigError(where, "",
                          "not an NDBC standard meteorological header: expected the columns YY "
                          "MM DD hh, WVHT, DPD and APD");
      }
      return;
    }
    if (!have_header) {
      throw ConfigError(where, "", "no NDBC header line (#YY MM DD hh mm ... WVHT DPD APD ...)");
    }
    if (tok.size() < columns) {
      throw ConfigError(
          where, "",
          fmt::format("expected {} fields as in the header, got {}", columns, tok.size()));
    }
    StdmetRecord r;
    const auto col = [](int c) { return static_cast<std::size_t>(c); };
    r.time =
        stamps.read(n, line, tok, col(c_year), col(c_month), col(c_day), col(c_hour), c_minute);
    const auto value = [&](int c, std::string_view name) {
      return wave_value(tok[col(c)], cell_at(origin, n, line, tok[col(c)]), name);
    };
    r.wvht = value(c_wvht, "WVHT");
    r.dpd = value(c_dpd, "DPD");
    r.apd = value(c_apd, "APD");
    data.records.push_back(r);
  });
  if (!have_header) {
    throw ConfigError(SourceLocation{origin}, "", "empty file: no NDBC header line");
  }
  return data;
}

StdmetData read_stdmet(const std::string& path, const std::string& label) {
  return parse_stdmet(read_text_input(path, label), path);
}

SwdenData parse_swden(const std::string& input, const std::string& origin) {
  const std::string_view text = without_bom(input);
  SwdenData data;
  std::size_t time_fields = 0;
  bool have_header = false;
  TimeStamps stamps(origin);
  for_each_line(text, [&](int n, std::string_view line) {
    const auto tok = split_ws(line);
    if (tok.empty()) return;
    const SourceLocation where = cell_at(origin, n, line, tok.front());
    if (is_header(tok.front())) {
      if (have_header) return;
      have_header = true;
      for (const auto& t : tok) {
        double f = 0.0;
        if (t.find('.') != std::string_view::npos && to_double(t, f)) {
          if (!(f > 0.0) || !std::isfinite(f)) {
            throw ConfigError(cell_at(origin, n, line, t), "",
                              fmt::format("bad frequency '{}' in the swden header (expected a "
                                          "positive number)",
                                          std::string(t)));
          }
          data.frequency.push_back(f);
        } else if (data.frequency.empty()) {
          ++time_fields;
        } else {
          throw ConfigError(cell_at(origin, n, line, t), "",
                            fmt::format("bad frequency '{}' in the swden header", std::string(t)));
        }
      }
      if (data.frequency.size() < 2 || time_fields < 4) {
        throw ConfigError(where, "",
                          "not an NDBC swden header: expected '#YY MM DD hh mm' then the "
                          "frequencies [Hz]");
      }
      for (std::size_t i = 1; i < data.frequency.size(); ++i) {
        if (!(data.frequency[i] > data.frequency[i - 1])) {
          throw ConfigError(cell_at(origin, n, line, tok[time_fields + i]), "",
                            "swden frequencies must increase");
        }
      }
      return;
    }
    if (!have_header) throw ConfigError(where, "", "no swden header line (#YY MM DD hh mm f...)");
    if (tok.size() != time_fields + data.frequency.size()) {
      throw ConfigError(where, "",
                        fmt::format("expected {} fields as in the header, got {}",
                                    time_fields + data.frequency.size(), tok.size()));
    }
    const NdbcTime t = stamps.read(n, line, tok, 0, 1, 2, 3, time_fields > 4 ? 4 : -1);
    std::vector<double> s;
    s.reserve(data.frequency.size());
    for (std::size_t i = time_fields; i < tok.size(); ++i) {
      const SourceLocation at = cell_at(origin, n, line, tok[i]);
      double v = 0.0;
      if (!to_double(tok[i], v) || !std::isfinite(v)) {
        throw ConfigError(at, "", fmt::format("bad spectral density '{}'", std::string(tok[i])));
      }
      if (v < 0.0) {
        throw ConfigError(at, "",
                          fmt::format("negative spectral density {} (missing values are 999)",
                                      std::string(tok[i])));
      }
      s.push_back(v >= 999.0 ? kNaN : v);
    }
    data.time.push_back(t);
    data.density.push_back(std::move(s));
  });
  if (!have_header) throw ConfigError(SourceLocation{origin}, "", "empty file: no swden header");
  return data;
}

SwdenData read_swden(const std::string& path, const std::string& label) {
  return parse_swden(read_text_input(path, label), path);
}

std::vector<double> ndbc_bandwidths(const std::vector<double>& f) {
  const std::size_t n = f.size();
  std::vector<double> df(n, 0.0);
  if (n < 2) return df;
  std::vector<double> edge(n + 1);
  for (std::size_t i = 1; i < n; ++i) edge[i] = 0.5 * (f[i - 1] + f[i]);
  edge[0] = f[0] - (edge[1] - f[0]);
  edge[n] = f[n - 1] + (f[n - 1] - edge[n - 1]);
  for (std::size_t i = 0; i < n; ++i) df[i] = edge[i + 1] - edge[i];
  return df;
}

DiscreteSpectrum swden_spectrum(const SwdenData& data, std::size_t row) {
  DiscreteSpectrum s;
  s.f = data.frequency;
  s.df = ndbc_bandwidths(data.frequency);
  s.S = data.density.at(row);
  for (double& v : s.S) {
    if (!std::isfinite(v)) v = 0.0;
  }
  return s;
}

SiteSeaStates site_sea_states(const StdmetData& data, const ScatterOptions& opt) {
  // Te from the stdmet period by the ratios of the assumed spectral shape (spectra.hpp).
  const double factor = opt.period == PeriodSource::apd
                            ? te_over_tp(opt.gamma) / tz_over_tp(opt.gamma)
                            : te_over_tp(opt.gamma);
  SiteSeaStates out;
  for (const auto& r : data.records) {
    const double p = opt.period == PeriodSource::apd ? r.apd : r.dpd;
    if (!std::isfinite(r.wvht) || !std::isfinite(p)) {
      out.skipped += 1.0;
      continue;
    }
    out.hm0.push_back(r.wvht);
    out.te.push_back(p * factor);
  }
  if (out.hm0.empty()) {
    // The other period, when the record has it with WVHT: name the option that uses it.
    const bool apd = opt.period == PeriodSource::apd;
    std::size_t other = 0;
    for (const auto& r : data.records) {
      if (std::isfinite(r.wvht) && std::isfinite(apd ? r.dpd : r.apd)) ++other;
    }
    throw ConfigError(
        SourceLocation{data.origin}, "",
        fmt::format("no valid sea state: none of the {} data rows has both WVHT and {}{}",
                    data.records.size(), apd ? "APD" : "DPD",
                    other == 0 ? std::string()
                               : fmt::format(" ({} have WVHT and {}: use that period, --period "
                                             "{} or period='{}')",
                                             other, apd ? "DPD" : "APD", apd ? "dpd" : "apd",
                                             apd ? "dpd" : "apd")));
  }
  return out;
}

ScatterTable scatter_table(const StdmetData& data, std::vector<double> hs, std::vector<double> te,
                           const ScatterOptions& opt) {
  const SiteSeaStates seas = site_sea_states(data, opt);
  std::vector<std::pair<double, double>> states;
  for (std::size_t k = 0; k < seas.hm0.size(); ++k) states.emplace_back(seas.hm0[k], seas.te[k]);
  ScatterTable t;
  t.skipped = seas.skipped;
  if (hs.empty() || te.empty()) {
    double hmax = 0.0, tmin = 1e300, tmax = 0.0;
    for (const auto& [h, e] : states) {
      hmax = std::max(hmax, h);
      tmin = std::min(tmin, e);
      tmax = std::max(tmax, e);
    }
    if (hs.empty()) {
      for (double c = 0.25; c - 0.25 <= hmax; c += 0.5) hs.push_back(c);
    }
    if (te.empty() && !states.empty()) {
      for (double c = std::floor(tmin) + 0.5; c - 0.5 <= tmax; c += 1.0) te.push_back(c);
    }
  }
  t.hs = std::move(hs);
  t.te = std::move(te);
  if (t.hs.size() > 1) t.hs_width = t.hs[1] - t.hs[0];
  if (t.te.size() > 1) t.te_width = t.te[1] - t.te[0];
  t.count.assign(t.hs.size() * t.te.size(), 0.0);
  auto bin = [](const std::vector<double>& centres, double width, double v) -> std::ptrdiff_t {
    if (centres.empty()) return -1;
    const double x = std::floor((v - (centres.front() - 0.5 * width)) / width);
    if (x < 0.0 || x >= static_cast<double>(centres.size())) return -1;
    return static_cast<std::ptrdiff_t>(x);
  };
  for (const auto& [h, e] : states) {
    t.records += 1.0;
    const auto i = bin(t.hs, t.hs_width, h);
    const auto j = bin(t.te, t.te_width, e);
    if (i < 0 || j < 0) {
      t.outside += 1.0;
      continue;
    }
    t.count[static_cast<std::size_t>(i) * t.te.size() + static_cast<std::size_t>(j)] += 1.0;
  }
  return t;
}

}  // namespace wavebuoy
