// Environmental contours of (Hm0, Te) (docs/model.md §19.1): MHKiT's
// wave.contours.environmental_contours with method 'PCA' (Eckert-Gallup et al. 2016) and, as
// ContourMethod::iform, its 'rosenblatt' I-FORM contour on a fitted joint distribution (Weibull
// Hm0, lognormal Te | Hm0). Sampling sea states along a contour. Knows no model.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace wavebuoy::stats {

enum class ContourMethod { pca, iform };
std::string_view contour_method_name(ContourMethod method);  // "pca", "iform"
ContourMethod parse_contour_method(std::string_view name);   // ConfigError if unknown

struct ContourOptions {
  ContourMethod method = ContourMethod::pca;
  double return_period_years = 100.0;
  double sea_state_s = 3600.0;  // the duration one (Hm0, Te) pair stands for
  std::size_t points = 1000;    // MHKiT's nb_steps: angles linspace(0, 2 pi, points)
  std::size_t bin_size = 250;   // PCA: points per bin of the sorted first component
};

struct Contour {
  ContourMethod method = ContourMethod::pca;
  std::vector<double> hm0_m, te_s;  // closed: the first and last points coincide (angle 0, 2 pi)
  // The fitted parameters (docs/model.md §19.1 names each), for the JSON.
  std::vector<std::pair<std::string, double>> parameters;
  [[nodiscard]] double parameter(std::string_view name) const;  // ConfigError if absent
};

// The contour of the record (hm0[i], te[i]). Bad input (ConfigError): sizes differ, fewer than
// 8 points, a non-finite or non-positive value, return period not above the sea-state duration,
// fewer than 2 points, bin size 0. A fit that fails is a NumericalError.
Contour environmental_contour(std::span<const double> hm0, std::span<const double> te,
                              const ContourOptions& options = {});

// MHKiT's _principal_component_analysis (docs/model.md §19.1 steps 0-5): the sign-corrected
// principal axes (rows: components), the shift of component 2, the inverse Gaussian of
// component 1 (scipy invgauss: mu, loc = 0, scale), the bins of the sorted component 1 (their
// means and component 2's mean and std), the linear fit of the means and the quadratic of the
// std (sigma: np.polyval order, x^2 first).
struct PcaFit {
  std::array<std::array<double, 2>, 2> principal_axes{};
  double shift = 0.0;
  double invgauss_mu = 0.0, invgauss_loc = 0.0, invgauss_scale = 0.0;
  std::size_t bin_size = 0;
  std::vector<double> bin_x1_mean, bin_x2_mean, bin_x2_std;
  double mu_slope = 0.0, mu_intercept = 0.0;
  std::array<double, 3> sigma{};
};
PcaFit principal_component_analysis(std::span<const double> hm0, std::span<const double> te,
                                    std::size_t bin_size = 250);

struct SeaState {
  double hm0_m = 0.0, te_s = 0.0;
};
// n sea states evenly spaced along the closed contour by arc length, each axis scaled by the
// contour's span in it (so that metres and seconds weigh alike), the segments with an end at
// Hm0 = 0 (the PCA's clipped part) left out: the first at the contour's first point (angle 0;
// the first unclipped one), then every L / n. n = 0 or a contour of fewer than 2 points:
// ConfigError.
std::vector<SeaState> sample_contour(const Contour& contour, std::size_t n);

}  // namespace wavebuoy::stats
