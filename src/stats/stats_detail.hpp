// Helpers shared by the statistics (src/stats/*.cpp): errors, checks, the NLopt minimiser, the
// numpy conventions (linspace, histogram bins, std) the MHKiT algorithms rely on.
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace wavebuoy::stats::detail {

// ConfigError "WHAT: MESSAGE" (bad input).
[[noreturn]] void bad_input(const char* what, const std::string& message);
// NumericalError "WHAT: MESSAGE" (a fit that failed).
[[noreturn]] void fit_failed(const char* what, const std::string& message);

// Every value finite, else bad_input naming `name` and the first bad index.
void check_finite(const char* what, const char* name, std::span<const double> x);

double mean(std::span<const double> x);
// numpy's std (ddof = 0) and var.
double std_dev(std::span<const double> x);

// Minimises f from x0 with NLopt's Nelder-Mead (initial steps as scipy's fmin: 5 % of each
// non-zero coordinate, 0.00025 for a zero one), restarted once from its result, to a relative
// tolerance far below scipy's (1e-4): the same minimum, more digits. f may return HUGE_VAL.
// Throws fit_failed(what, ...) if NLopt fails or the minimum is not finite.
std::vector<double> minimize_nelder_mead(const std::function<double(const std::vector<double>&)>& f,
                                         std::vector<double> x0, const char* what);

// The Nelder-Mead of scipy.optimize.fmin, as scipy.stats' fit calls it (xtol = ftol = 1e-4
// absolute, at most 200 n evaluations and iterations, the initial simplex 5 % along each non-zero
// coordinate or 0.00025, reflection 1, expansion 2, contraction 0.5, shrink 0.5, a stable sort
// of the vertices after each step): the same path and so the same estimates as scipy, including
// where the likelihood has no regular maximum. Throws fit_failed if the result is not finite.
std::vector<double> scipy_fmin(const std::function<double(const std::vector<double>&)>& f,
                               std::vector<double> x0, const char* what);

// scipy's _penalized_nnlf penalty for a point outside the support or of non-finite logpdf:
// 100 log(DBL_MAX) each.
double bad_point_penalty();

// numpy.linspace(start, stop, num) (start + i step, the last set to stop).
std::vector<double> linspace(double start, double stop, std::size_t num);
// numpy.histogram's edges for `bins` equal bins over [lo, hi] (lo == hi: [lo - 0.5, hi + 0.5])
// and the bin index of a value inside them (numpy's rounding corrections included).
std::vector<double> histogram_edges(double lo, double hi, std::size_t bins);
std::size_t histogram_bin(const std::vector<double>& edges, double v);

}  // namespace wavebuoy::stats::detail
