// Rainflow counting, damage-equivalent loads and Miner's sum (docs/model.md §19.3).
#include "wavebuoy/stats/fatigue.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "stats_detail.hpp"

namespace wavebuoy::stats {

namespace {

// fatpack's find_reversals on the values z (already classified, or exact): the last index of the
// first run of equal values, every index where the direction changes (the last of its run), the
// last point. `z` has at least 2 values.
std::vector<double> reversals_of(const std::vector<double>& z) {
  // ix: the last index of every run of equal values but the final run, then the first index of
  // the final run.
  std::vector<std::size_t> ix;
  for (std::size_t n = 0; n + 1 < z.size(); ++n) {
    if (z[n + 1] != z[n]) ix.push_back(n);
  }
  if (ix.empty()) return {};  // constant
  ix.push_back(ix.back() + 1);
  std::vector<std::size_t> rev{ix[0]};
  for (std::size_t j = 0; j + 2 < ix.size(); ++j) {
    const double d1 = z[ix[j + 1]] - z[ix[j]];
    const double d2 = z[ix[j + 2]] - z[ix[j + 1]];
    if (d1 * d2 < 0.0) rev.push_back(ix[j + 1]);
  }
  const std::size_t last = ix.back();
  if (rev.size() < 2) {
    rev.push_back(last);
  } else if ((z[rev.back()] - z[rev[rev.size() - 2]]) * (z[last] - z[rev.back()]) < 0.0) {
    rev.push_back(last);
  }
  std::vector<double> out;
  out.reserve(rev.size());
  for (const std::size_t i : rev) out.push_back(z[i]);
  return out;
}

// The four-point pass: closed cycles appended to `cycles`; returns the residue.
std::vector<double> four_point(std::span<const double> rev, std::vector<Cycle>& cycles) {
  std::vector<double> residue;
  residue.reserve(rev.size());
  for (const double r : rev) {
    residue.push_back(r);
    while (residue.size() >= 4) {
      const std::size_t n = residue.size();
      const double s0 = residue[n - 4], s1 = residue[n - 3], s2 = residue[n - 2],
                   s3 = residue[n - 1];
      const double d1 = std::abs(s1 - s0), d2 = std::abs(s2 - s1), d3 = std::abs(s3 - s2);
      if (d2 <= d1 && d2 <= d3) {
        cycles.push_back({std::abs(s2 - s1), 0.5 * (s1 + s2), 1.0});
        residue.erase(residue.end() - 3, residue.end() - 1);
      } else {
        break;
      }
    }
  }
  return residue;
}

// fatpack's concatenate_reversals(r, r): the residue joined to itself, dropping none, one or two
// points at the join so that the result alternates.
std::vector<double> joined(const std::vector<double>& r) {
  const std::size_t n = r.size();
  const double d_start = r[1] - r[0], d_end = r[n - 1] - r[n - 2], d_join = r[0] - r[n - 1];
  const double t1 = d_end * d_start, t2 = d_end * d_join;
  std::vector<double> out;
  out.reserve(2 * n);
  const bool drop_end = !(t1 > 0.0 && t2 < 0.0) && !(t1 < 0.0 && t2 >= 0.0);  // R1[:-1]
  const bool drop_start = t2 >= 0.0;                                          // R2[1:]
  out.insert(out.end(), r.begin(), drop_end ? r.end() - 1 : r.end());
  out.insert(out.end(), drop_start ? r.begin() + 1 : r.begin(), r.end());
  return out;
}

}  // namespace

std::vector<double> reversals(std::span<const double> x, std::size_t load_classes) {
  detail::check_finite("rainflow", "x", x);
  if (x.size() < 2) return {};
  std::vector<double> z(x.begin(), x.end());
  if (load_classes > 0) {
    const auto [lo_it, hi_it] = std::minmax_element(x.begin(), x.end());
    const double ymin = *lo_it, ymax = *hi_it;
    if (ymin == ymax) return {};
    const double k = static_cast<double>(load_classes);
    const double dy = (ymax - ymin) / (2.0 * k);
    const std::vector<double> edges = detail::linspace(ymin - dy, ymax + dy, load_classes + 2);
    const double d_class = edges[1] - edges[0];
    for (double& v : z) {
      // numpy.digitize (right=False): i with edges[i-1] <= v < edges[i]
      const auto i = std::upper_bound(edges.begin(), edges.end(), v) - edges.begin();
      v = edges[0] + d_class / 2.0 + static_cast<double>(i - 1) * d_class;
    }
  }
  return reversals_of(z);
}

std::vector<Cycle> rainflow(std::span<const double> x, const RainflowOptions& options) {
  const std::vector<double> rev = reversals(x, options.load_classes);
  std::vector<Cycle> cycles;
  if (rev.size() < 2) return cycles;
  const std::vector<double> residue = four_point(rev, cycles);
  if (options.residue == Residue::half) {
    for (std::size_t i = 0; i + 1 < residue.size(); ++i) {
      cycles.push_back(
          {std::abs(residue[i + 1] - residue[i]), 0.5 * (residue[i + 1] + residue[i]), 0.5});
    }
  } else if (residue.size() >= 2) {
    const std::vector<double> twice = joined(residue);
    (void)four_point(twice, cycles);
  }
  return cycles;
}

RangeCount range_count(std::span<const Cycle> cycles, std::size_t bins) {
  if (bins == 0) detail::bad_input("range_count", "the number of bins must be at least 1");
  RangeCount out;
  if (cycles.empty()) return out;
  double lo = cycles[0].range, hi = cycles[0].range;
  for (const Cycle& c : cycles) {
    lo = std::min(lo, c.range);
    hi = std::max(hi, c.range);
  }
  const std::vector<double> edges = detail::histogram_edges(lo, hi, bins);
  out.count.assign(bins, 0.0);
  out.range.resize(bins);
  for (std::size_t i = 0; i < bins; ++i) out.range[i] = edges[i] + (edges[i + 1] - edges[i]) / 2.0;
  for (const Cycle& c : cycles) out.count[detail::histogram_bin(edges, c.range)] += c.count;
  return out;
}

double damage_equivalent_load(std::span<const double> x, double m, std::size_t bins,
                              double data_length_s, double equivalent_frequency_hz) {
  const char* what = "damage_equivalent_load";
  if (!(m > 0.0) || !std::isfinite(m)) {
    detail::bad_input(what, fmt::format("the S-N slope m = {} must be positive", m));
  }
  if (bins == 0) detail::bad_input(what, "the number of bins must be at least 1");
  if (!(data_length_s > 0.0) || !std::isfinite(data_length_s)) {
    detail::bad_input(what, fmt::format("the data length {} s must be positive", data_length_s));
  }
  if (!(equivalent_frequency_hz > 0.0) || !std::isfinite(equivalent_frequency_hz)) {
    detail::bad_input(what, fmt::format("the equivalent frequency {} Hz must be positive",
                                        equivalent_frequency_hz));
  }
  if (x.size() < 2) {
    detail::bad_input(what, fmt::format("the series has {} point(s): at least 2 needed", x.size()));
  }
  const std::vector<Cycle> cycles = rainflow(x, {Residue::repeat, 256});
  if (cycles.empty()) {
    detail::bad_input(what, "no rainflow cycle in the series (it is constant)");
  }
  const RangeCount rc = range_count(cycles, bins);
  double sum = 0.0;
  for (std::size_t i = 0; i < bins; ++i) sum += std::pow(rc.range[i], m) * rc.count[i];
  return std::pow(sum / (data_length_s * equivalent_frequency_hz), 1.0 / m);
}

double miner_damage(std::span<const Cycle> cycles, double m, double k) {
  if (!(m > 0.0) || !std::isfinite(m)) {
    detail::bad_input("miner_damage", fmt::format("the S-N slope m = {} must be positive", m));
  }
  if (!(k > 0.0) || !std::isfinite(k)) {
    detail::bad_input("miner_damage", fmt::format("the S-N constant k = {} must be positive", k));
  }
  double d = 0.0;
  for (const Cycle& c : cycles) d += c.count * std::pow(c.range, m) / k;
  return d;
}

}  // namespace wavebuoy::stats
