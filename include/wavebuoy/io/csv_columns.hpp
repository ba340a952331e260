// Numeric columns of a data CSV found by their header names (the loads statistics' inputs: an
// (Hm0, Te) record, a response time series such as `wavebuoy simulate`'s CSV), and input files
// that may be gzip-compressed. At the bottom of the layers, with files.hpp.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace wavebuoy {

// read_text_input (same checks and budget), then, when the bytes start with gzip's magic
// (1f 8b), their decompression (zlib; several members allowed). A corrupt or truncated gzip
// stream is bad input (ConfigError "LABEL PATH: not a valid gzip file: REASON"); the
// decompressed text counts against the same budget (kMaxTextInputBytes).
std::string read_text_input_gz(const std::string& path, const std::string& label = "");
// The same on bytes already read (`origin` names them in messages).
std::string gunzip_if_compressed(std::string bytes, const std::string& origin);

struct CsvNumericColumns {
  std::vector<std::string> names;            // as asked, in that order
  std::vector<std::vector<double>> columns;  // one per name, in row order
  std::vector<int> lines;                    // each row's line in the file (1-based)
};

// The columns `names` of a CSV text with a header line (the first non-blank line; cells split
// and trimmed as split_csv_cells does; a leading BOM dropped). A name matches a header cell
// exactly, else ignoring ASCII case when that is unambiguous. Every data row must have the
// header's number of cells. A cell of a wanted column is a number (std::from_chars: "nan",
// "inf" accepted) or empty (NaN): the caller decides what to drop. Bad input is ConfigError
// (origin:line:column): no header, a missing column (listing the header's), a row of the wrong
// width, a cell that is not a number, no data row.
CsvNumericColumns read_csv_numeric_columns(std::string_view text, const std::string& origin,
                                           const std::vector<std::string>& names);

}  // namespace wavebuoy
