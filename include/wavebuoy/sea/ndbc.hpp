// NOAA NDBC data (https://www.ndbc.noaa.gov/measdes.shtml): standard meteorological (stdmet)
// files for the sea states of a site, spectral wave density (swden) files for measured spectra,
// and the joint occurrence (scatter) table of Hm0 and Te on IEC TS 62600-100 bins.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "wavebuoy/sea/spectra.hpp"

namespace wavebuoy {

struct NdbcTime {
  int year = 0, month = 0, day = 0, hour = 0, minute = 0;
};

// One stdmet row's wave fields; NaN where the file has a missing code (99, 999, 9999, MM).
struct StdmetRecord {
  NdbcTime time;
  double wvht = 0.0;  // significant wave height [m]
  double dpd = 0.0;   // dominant (peak) period [s]
  double apd = 0.0;   // average (zero-crossing) period [s]
};

struct StdmetData {
  std::vector<StdmetRecord> records;              // every data row, in file order
  std::string origin;                             // the file it was read from
  [[nodiscard]] std::size_t valid_waves() const;  // rows with WVHT, DPD and APD all present
};

// The official format (a "#YY MM DD hh mm ..." header and a "#yr mo dy ..." units line), older
// headers without '#' ("YYYY MM DD hh ..."), two-digit years, and whitespace variants (any run
// of blanks, months without a leading zero), a leading UTF-8 BOM. Columns are found by name
// (WVHT, DPD, APD). Throws ConfigError (file:line:column of the cell) for a missing column, a
// malformed row, a time field out of its range (month 1-12, day 1-31, hour 0-23, minute 0-59), a
// duplicate time stamp, a negative or non-finite value; read_stdmet throws "LABEL PATH: ..." for
// a directory or an unreadable file (read_text_input; `label` names the option or key).
StdmetData parse_stdmet(const std::string& text, const std::string& origin);
StdmetData read_stdmet(const std::string& path, const std::string& label = "");

// A swden file: a "#YY MM DD hh mm f1 f2 ..." header giving the frequencies [Hz], then one row
// of S(f) [m^2/Hz] per time. Checked as parse_stdmet checks (times, duplicates, negative values),
// and the frequencies must be positive and increasing.
struct SwdenData {
  std::vector<double> frequency;
  std::vector<NdbcTime> time;
  std::vector<std::vector<double>> density;  // [row][bin]; NaN for missing (999)
};
SwdenData parse_swden(const std::string& text, const std::string& origin);
SwdenData read_swden(const std::string& path, const std::string& label = "");

// Bin widths of an NDBC frequency layout: edges halfway between neighbouring centres, the first
// and last bins symmetric about their centres.
std::vector<double> ndbc_bandwidths(const std::vector<double>& frequency);
// Row `row` of a swden file as a discrete spectrum (missing values count as 0).
DiscreteSpectrum swden_spectrum(const SwdenData& data, std::size_t row);

// Which stdmet period gives Te: APD (a zero-crossing period, Te = APD (Te/Tz) of the assumed
// spectral shape) or DPD (a peak period, Te = DPD (Te/Tp)).
enum class PeriodSource { apd, dpd };

// IEC TS 62600-100 joint occurrence table: bins of width hs_width x te_width centred on hs[i],
// te[j]; a record falls in the bin whose [centre - width/2, centre + width/2) holds it.
struct ScatterTable {
  std::vector<double> hs, te;  // bin centres [m], [s]
  double hs_width = 0.5, te_width = 1.0;
  std::vector<double> count;  // records per bin, hs-major: count[i * te.size() + j]
  double records = 0.0;       // sea states used (valid WVHT and period)
  double outside = 0.0;       // of those, outside every bin
  double skipped = 0.0;       // rows without a valid WVHT or period
  [[nodiscard]] double frequency(std::size_t i, std::size_t j) const {
    return records > 0.0 ? count[i * te.size() + j] / records : 0.0;
  }
};

struct ScatterOptions {
  PeriodSource period = PeriodSource::apd;
  double gamma = 1.0;  // spectral shape assumed for the period conversion (1 = PM)
};

// The record's sea states (Hm0, Te), in file order, Te from its APD or DPD by the ratios of the
// assumed spectral shape: the states the scatter table bins (and an environmental contour is fitted
// to). ConfigError as scatter_table for a record without any.
struct SiteSeaStates {
  std::vector<double> hm0, te;  // [m], [s]
  double skipped = 0.0;         // rows without a valid WVHT or period
};
SiteSeaStates site_sea_states(const StdmetData& data, const ScatterOptions& options = {});

// The table on the given bins. Empty hs/te: IEC default bins (0.5 m, 1 s) covering the record.
// A record without any valid sea state (WVHT and the period) is a ConfigError naming its file.
ScatterTable scatter_table(const StdmetData& data, std::vector<double> hs, std::vector<double> te,
                           const ScatterOptions& options = {});

}  // namespace wavebuoy
