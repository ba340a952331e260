// Fatigue statistics of a load series (docs/model.md §19.3): rainflow counting (ASTM E1049's
// four-point rule, with the residue treated as fatpack and MHKiT treat it), the damage-equivalent
// load of MHKiT's loads.general.damage_equivalent_load, and Miner's sum. Knows no model.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace wavebuoy::stats {

// One rainflow cycle: its range (max - min), mean ((max + min) / 2) and count (1 for a full
// cycle, 0.5 for a half cycle of the residue when Residue::half is asked).
struct Cycle {
  double range = 0.0, mean = 0.0, count = 0.0;
};

// What becomes of the residue (the reversals left after the four-point pass):
//   repeat: fatpack's and MHKiT's rule (ISO 12110-2 A.3.3.2): the residue is joined to itself
//           and counted again with the four-point rule; the cycles it closes count 1 each.
//   half:   ASTM E1049 §5.4.4: each range between successive residue reversals is a half cycle.
enum class Residue { repeat, half };

struct RainflowOptions {
  Residue residue = Residue::repeat;
  // 0: the exact values. k > 0: fatpack's find_reversals classification first: every value is
  // replaced by the midpoint of its class among k + 1 classes of width (max - min) / k centred on
  // min, min + w, ..., max (MHKiT's DEL takes k = 256).
  std::size_t load_classes = 0;
};

// The reversals (peaks and valleys) of `x`, first and last points included, as fatpack's
// find_reversals gives them (after the classification when load_classes > 0). Non-finite values
// are bad input (ConfigError). Fewer than 2 points: empty.
std::vector<double> reversals(std::span<const double> x, std::size_t load_classes = 0);

// The rainflow cycles of `x`: the four-point rule on the reversals (a range S2 - S1 that is no
// larger than its neighbours is a closed cycle), then the residue as `options` says. Full cycles
// come first (in the order they close), then those of the residue. A series without reversals
// (monotone or constant) gives no cycles under Residue::half, one full cycle of its range under
// Residue::repeat (the joined residue closes it), none when constant.
std::vector<Cycle> rainflow(std::span<const double> x, const RainflowOptions& options = {});

// numpy.histogram of the cycle ranges into `bins` equal bins over [min range, max range]
// (weighted by the counts), with the bin midpoints: fatpack's find_range_count.
struct RangeCount {
  std::vector<double> range;  // bin midpoints
  std::vector<double> count;  // cycles per bin
};
RangeCount range_count(std::span<const Cycle> cycles, std::size_t bins);

// MHKiT's damage_equivalent_load: rainflow with 256 load classes and the repeated residue, the
// ranges binned into `bins` bins (their midpoints S_i, counts N_i), then
//   DEL = ( sum_i N_i S_i^m / (f_eq T) )^(1/m),  T = data_length_s, f_eq = equivalent_frequency_hz
// (MHKiT: f_eq = 1 Hz). No cycle at all (a constant series) is bad input, as in fatpack.
double damage_equivalent_load(std::span<const double> x, double m, std::size_t bins,
                              double data_length_s, double equivalent_frequency_hz = 1.0);

// Miner's sum of the cycles on the S-N curve N(S) = k S^-m (S: the cycle range, in the units of
// the series; k in those units^m): D = sum_i n_i S_i^m / k, with n_i the cycle's count.
double miner_damage(std::span<const Cycle> cycles, double m, double k);

}  // namespace wavebuoy::stats
