// NOAA NDBC stdmet and swden readers, and the IEC TS 62600-100 scatter table.
#include "wavebuoy/sea/ndbc.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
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
void for_each_line(const std::string& text, F&& f) {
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

int to_int(std::string_view s, const SourceLocation& where, std::string_view what) {
  double v = 0.0;
  if (!to_double(s, v) || v != std::floor(v)) {
    throw ConfigError(
        where, "",
        fmt::format("bad {} field '{}' (expected a whole number)", what, std::string(s)));
  }
  return static_cast<int>(v);
}

// NDBC missing-value codes: MM (realtime), 99 / 99.0 / 99.00 / 999 / 9999 (historical).
double wave_value(std::string_view s, const SourceLocation& where, std::string_view column) {
  if (s == "MM") return kNaN;
  double v = 0.0;
  if (!to_double(s, v)) {
    throw ConfigError(where, "",
                      fmt::format("bad {} value '{}' (expected a number or MM)",
                                  std::string(column), std::string(s)));
  }
  return v >= 99.0 || v < 0.0 ? kNaN : v;
}

}  // namespace

std::size_t StdmetData::valid_waves() const {
  return static_cast<std::size_t>(std::count_if(records.begin(), records.end(), [](const auto& r) {
    return std::isfinite(r.wvht) && std::isfinite(r.dpd) && std::isfinite(r.apd);
  }));
}

StdmetData parse_stdmet(const std::string& text, const std::string& origin) {
  StdmetData data;
  int c_year = -1, c_month = -1, c_day = -1, c_hour = -1, c_minute = -1;
  int c_wvht = -1, c_dpd = -1, c_apd = -1;
  std::size_t columns = 0;
  bool have_header = false;
  for_each_line(text, [&](int n, std::string_view line) {
    const auto tok = split_ws(line);
    if (tok.empty()) return;
    const SourceLocation where{origin, n, 1};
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
    r.time.year = to_int(tok[static_cast<std::size_t>(c_year)], where, "year");
    if (r.time.year < 100) r.time.year += 1900;  // two-digit years of the old files
    r.time.month = to_int(tok[static_cast<std::size_t>(c_month)], where, "month");
    r.time.day = to_int(tok[static_cast<std::size_t>(c_day)], where, "day");
    r.time.hour = to_int(tok[static_cast<std::size_t>(c_hour)], where, "hour");
    if (c_minute >= 0) {
      r.time.minute = to_int(tok[static_cast<std::size_t>(c_minute)], where, "minute");
    }
    r.wvht = wave_value(tok[static_cast<std::size_t>(c_wvht)], where, "WVHT");
    r.dpd = wave_value(tok[static_cast<std::size_t>(c_dpd)], where, "DPD");
    r.apd = wave_value(tok[static_cast<std::size_t>(c_apd)], where, "APD");
    data.records.push_back(r);
  });
  if (!have_header) {
    throw ConfigError(SourceLocation{origin}, "", "empty file: no NDBC header line");
  }
  return data;
}

StdmetData read_stdmet(const std::string& path) {
  return parse_stdmet(read_file(path), path);
}

SwdenData parse_swden(const std::string& text, const std::string& origin) {
  SwdenData data;
  std::size_t time_fields = 0;
  bool have_header = false;
  for_each_line(text, [&](int n, std::string_view line) {
    const auto tok = split_ws(line);
    if (tok.empty()) return;
    const SourceLocation where{origin, n, 1};
    if (is_header(tok.front())) {
      if (have_header) return;
      have_header = true;
      for (const auto& t : tok) {
        double f = 0.0;
        if (t.find('.') != std::string_view::npos && to_double(t, f)) {
          data.frequency.push_back(f);
        } else if (data.frequency.empty()) {
          ++time_fields;
        } else {
          throw ConfigError(where, "",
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
          throw ConfigError(where, "", "swden frequencies must increase");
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
    NdbcTime t;
    t.year = to_int(tok[0], where, "year");
    if (t.year < 100) t.year += 1900;
    t.month = to_int(tok[1], where, "month");
    t.day = to_int(tok[2], where, "day");
    t.hour = to_int(tok[3], where, "hour");
    if (time_fields > 4) t.minute = to_int(tok[4], where, "minute");
    std::vector<double> s;
    s.reserve(data.frequency.size());
    for (std::size_t i = time_fields; i < tok.size(); ++i) {
      double v = 0.0;
      if (!to_double(tok[i], v)) {
        throw ConfigError(where, "", fmt::format("bad spectral density '{}'", std::string(tok[i])));
      }
      s.push_back(v >= 999.0 || v < 0.0 ? kNaN : v);
    }
    data.time.push_back(t);
    data.density.push_back(std::move(s));
  });
  if (!have_header) throw ConfigError(SourceLocation{origin}, "", "empty file: no swden header");
  return data;
}

SwdenData read_swden(const std::string& path) {
  return parse_swden(read_file(path), path);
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

ScatterTable scatter_table(const StdmetData& data, std::vector<double> hs, std::vector<double> te,
                           const ScatterOptions& opt) {
  // Te from the stdmet period by the ratios of the assumed spectral shape (spectra.hpp).
  const double factor = opt.period == PeriodSource::apd
                            ? te_over_tp(opt.gamma) / tz_over_tp(opt.gamma)
                            : te_over_tp(opt.gamma);
  std::vector<std::pair<double, double>> states;
  ScatterTable t;
  for (const auto& r : data.records) {
    const double p = opt.period == PeriodSource::apd ? r.apd : r.dpd;
    if (!std::isfinite(r.wvht) || !std::isfinite(p)) {
      t.skipped += 1.0;
      continue;
    }
    states.emplace_back(r.wvht, p * factor);
  }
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
