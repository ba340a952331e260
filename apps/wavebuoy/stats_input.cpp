// Inputs of the loads-statistics commands (stats_input.hpp).
#include "stats_input.hpp"

#include <fmt/format.h>

#include <cmath>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/csv_columns.hpp"

namespace wavebuoy::cli {

namespace {

CsvNumericColumns read_checked(const std::string& path, const std::vector<std::string>& names,
                               const std::string& flag) {
  const CsvNumericColumns cols =
      read_csv_numeric_columns(read_text_input_gz(path, flag), path, names);
  for (std::size_t k = 0; k < names.size(); ++k) {
    for (std::size_t i = 0; i < cols.columns[k].size(); ++i) {
      if (!std::isfinite(cols.columns[k][i])) {
        throw ConfigError(SourceLocation{path, cols.lines[i], 1}, "",
                          fmt::format("{} is {} (missing or not finite): the series must be "
                                      "complete",
                                      names[k], cols.columns[k][i]));
      }
    }
  }
  return cols;
}

}  // namespace

Series read_series(const std::string& path, const std::string& column,
                   const std::string& time_column, const std::string& flag) {
  CsvNumericColumns cols = read_checked(path, {time_column, column}, flag);
  return {std::move(cols.columns[0]), std::move(cols.columns[1])};
}

std::vector<double> read_series_column(const std::string& path, const std::string& column,
                                       const std::string& flag) {
  return std::move(read_checked(path, {column}, flag).columns[0]);
}

}  // namespace wavebuoy::cli
