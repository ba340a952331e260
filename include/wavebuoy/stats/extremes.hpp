// Short-term and long-term extreme distributions of a response series (docs/model.md §19.2), as
// MHKiT's loads.extreme computes them: global peaks, Weibull / Weibull tail / peaks-over-threshold
// fits of the peaks, block maxima with GEV or Gumbel fits, the automatic threshold of Neary et al.
// (2020) and the full-sea-state long-term mixture. Parameters follow scipy.stats' conventions
// (genextreme's shape c = -xi, genpareto's c = xi, exponweib with a = 1). Knows no model.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace wavebuoy::stats {

// MHKiT's global_peaks: the maximum of `x` between consecutive zero up-crossings (a sample where
// sign(x) increases to the next one), the last segment ending at the series' last point (which is
// itself excluded). The first maximum wins a tie. `t_peaks` (if given) receives their times.
std::vector<double> global_peaks(std::span<const double> t, std::span<const double> x,
                                 std::vector<double>* t_peaks = nullptr);

enum class ExtremeMethod {
  peaks_weibull,           // Weibull (scipy exponweib a = 1, loc = 0) fitted by MLE to the peaks
  peaks_weibull_tail_fit,  // mean of 7 least-squares Weibull cdf fits of the upper tails
  peaks_over_threshold,    // generalized Pareto (loc = 0) of the peaks above a threshold
  block_maxima_gev,        // GEV (scipy genextreme) fitted by MLE to the block maxima
  block_maxima_gumbel      // Gumbel (scipy gumbel_r) fitted by MLE to the block maxima
};
// "peaks_weibull", ... (as MHKiT spells them) and back; an unknown name is a ConfigError.
std::string_view method_name(ExtremeMethod method);
ExtremeMethod parse_extreme_method(std::string_view name);

// The distribution of the largest value in the short-term period. `parameters` are named in
// scipy's convention (docs/model.md §19.2):
//   peaks_*:              c, loc, scale (the peaks' Weibull), n_peaks, n_short_term
//   peaks_over_threshold: c, loc, scale (the excesses' genpareto), threshold, n_peaks,
//                         n_over_threshold, n_short_term
//   block_maxima_*:       [c,] loc, scale (of one block's maximum), n_blocks, blocks_short_term
// with n_short_term the expected number of peaks in the period (the cdf is F_peaks^n_short_term)
// and blocks_short_term the period over the block length (cdf F_block^blocks_short_term).
// The peaks' Weibull is fitted with loc = 0; a distribution whose loc is set otherwise is that of
// the peaks moved by loc (how a caller shifts the distribution of a fluctuation back by its mean).
struct ExtremeDistribution {
  ExtremeMethod method = ExtremeMethod::peaks_weibull;
  std::vector<std::pair<std::string, double>> parameters;

  [[nodiscard]] double parameter(std::string_view name) const;  // ConfigError if absent
  [[nodiscard]] double cdf(double x) const;
  [[nodiscard]] double pdf(double x) const;
  [[nodiscard]] double ppf(double q) const;  // q in (0, 1)
  // The mode of the distribution (the most probable largest value in the period).
  [[nodiscard]] double most_probable_maximum() const;
};

// MHKiT's short_term_extreme: the peaks methods take the global peaks of (t, x) and
// n_short_term = n_peaks t_short_term_s / (t.back() - t.front()); the block-maxima methods take
// the maxima of x over the blocks [i b, (i + 1) b), i < floor(t.back() / b), b = block_s (0: b =
// t_short_term_s, as MHKiT). `threshold` (peaks_over_threshold only): NaN = mean + 1.4 std of the
// peaks (MHKiT's default). Bad input (ConfigError): sizes differ, fewer than 2 points, non-finite
// values, t not increasing, too few peaks or blocks; a fit that fails is a NumericalError.
ExtremeDistribution short_term_extreme(std::span<const double> t, std::span<const double> x,
                                       ExtremeMethod method, double t_short_term_s,
                                       double block_s = 0.0,
                                       double threshold = std::numeric_limits<double>::quiet_NaN());

// MHKiT's block_maxima: the maximum of x in each block [i b, (i + 1) b), i < floor(t.back() / b).
std::vector<double> block_maxima(std::span<const double> t, std::span<const double> x,
                                 double block_s);

// The fits themselves (scipy parameters, see above), for the callers that have the peaks.
struct WeibullFit {
  double c = 0.0, scale = 0.0;
};
WeibullFit fit_weibull(std::span<const double> peaks);       // exponweib.fit(f0=1, floc=0)
WeibullFit fit_weibull_tail(std::span<const double> peaks);  // peaks_distribution_weibull_tail_fit
struct GevFit {
  double c = 0.0, loc = 0.0, scale = 0.0;
};
GevFit fit_gev(std::span<const double> maxima);     // genextreme.fit
GevFit fit_gumbel(std::span<const double> maxima);  // gumbel_r.fit (c = 0)
struct ParetoFit {
  double c = 0.0, scale = 0.0;
};
ParetoFit fit_genpareto(std::span<const double> excesses);  // genpareto.fit(floc=0)

// MHKiT's automatic_hs_threshold (Neary et al. 2020) on a series of peaks (an Hs record) sampled
// every `sampling_rate_hours`: the quantile (threshold) and its value (threshold_unit).
struct ThresholdRange {
  double min = 0.990, max = 0.995, step = 0.001;
};
struct AutomaticThreshold {
  double threshold = 0.0, threshold_unit = 0.0;
};
AutomaticThreshold automatic_threshold(std::span<const double> peaks, double sampling_rate_hours,
                                       const ThresholdRange& initial = {},
                                       std::size_t max_refinement = 5);

// MHKiT's full_seastate_long_term_extreme: the mixture sum_i w_i F_i(x) of short-term extreme
// distributions, the weights normalised to sum 1.
struct LongTermExtreme {
  std::vector<ExtremeDistribution> parts;
  std::vector<double> weights;  // normalised
  [[nodiscard]] double cdf(double x) const;
  [[nodiscard]] double ppf(double q) const;  // by root finding between the parts' quantiles
};
LongTermExtreme long_term_extreme(std::span<const ExtremeDistribution> parts,
                                  std::span<const double> weights);

}  // namespace wavebuoy::stats
