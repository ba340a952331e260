// Numeric CSV columns by name, and gzip-compressed inputs (csv_columns.hpp).
#include "wavebuoy/io/csv_columns.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/files.hpp"

namespace wavebuoy {

namespace {

bool iequal(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

bool blank(std::string_view line) {
  return std::all_of(line.begin(), line.end(),
                     [](char c) { return c == ' ' || c == '\t' || c == '\r'; });
}

}  // namespace

std::string gunzip_if_compressed(std::string bytes, const std::string& origin) {
  if (bytes.size() < 2 || static_cast<unsigned char>(bytes[0]) != 0x1f ||
      static_cast<unsigned char>(bytes[1]) != 0x8b) {
    return bytes;
  }
  const SourceLocation where{origin};
  z_stream zs{};
  if (inflateInit2(&zs, 16 + MAX_WBITS) != Z_OK) {
    throw ConfigError(where, "", "not a valid gzip file: zlib could not start");
  }
  std::string out;
  zs.next_in = reinterpret_cast<Bytef*>(bytes.data());
  zs.avail_in = static_cast<uInt>(bytes.size());
  constexpr std::size_t kBlock = 1 << 20;
  int ret = Z_OK;
  for (;;) {
    const std::size_t at = out.size();
    out.resize(at + kBlock);
    zs.next_out = reinterpret_cast<Bytef*>(out.data() + at);
    zs.avail_out = static_cast<uInt>(kBlock);
    ret = inflate(&zs, Z_NO_FLUSH);
    out.resize(at + kBlock - zs.avail_out);
    if (out.size() > kMaxTextInputBytes) {
      inflateEnd(&zs);
      throw ConfigError(where, "",
                        fmt::format("the decompressed file is larger than the input budget of "
                                    "{} MiB",
                                    kMaxTextInputBytes >> 20));
    }
    if (ret == Z_STREAM_END) {
      if (zs.avail_in == 0) break;
      // another gzip member follows
      if (inflateReset(&zs) != Z_OK) break;
      continue;
    }
    if (ret != Z_OK) {
      const std::string reason = zs.msg != nullptr ? zs.msg : fmt::format("zlib error {}", ret);
      inflateEnd(&zs);
      throw ConfigError(where, "", fmt::format("not a valid gzip file: {}", reason));
    }
    if (zs.avail_in == 0 && zs.avail_out != 0) {
      inflateEnd(&zs);
      throw ConfigError(where, "", "not a valid gzip file: the stream is truncated");
    }
  }
  inflateEnd(&zs);
  return out;
}

std::string read_text_input_gz(const std::string& path, const std::string& label) {
  std::string text = read_text_input(path, label);
  return gunzip_if_compressed(std::move(text), label.empty() ? path : label + " " + path);
}

CsvNumericColumns read_csv_numeric_columns(std::string_view text_in, const std::string& origin,
                                           const std::vector<std::string>& names) {
  const std::string_view text = without_bom(text_in);
  const auto fail = [&](int line, int column, const std::string& msg) {
    return ConfigError(SourceLocation{origin, line, column}, "", msg);
  };
  CsvNumericColumns out;
  out.names = names;
  out.columns.assign(names.size(), {});
  std::vector<std::size_t> index(names.size());
  std::size_t width = 0;
  bool have_header = false;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (blank(line)) continue;
    const std::vector<std::string_view> cells = split_csv_cells(line);
    if (!have_header) {
      have_header = true;
      width = cells.size();
      std::string listed;
      for (const auto& c : cells) listed += (listed.empty() ? "" : ", ") + std::string(c);
      for (std::size_t k = 0; k < names.size(); ++k) {
        std::size_t found = width, matches = 0;
        for (std::size_t j = 0; j < width; ++j) {
          if (cells[j] == names[k]) {
            found = j;
            matches = 1;
            break;
          }
        }
        if (found == width) {
          for (std::size_t j = 0; j < width; ++j) {
            if (iequal(cells[j], names[k])) {
              found = j;
              ++matches;
            }
          }
        }
        if (matches != 1) {
          throw fail(line_no, 1,
                     fmt::format("{} column '{}' in the header (its columns: {})",
                                 matches == 0 ? "no" : "more than one", names[k], listed));
        }
        index[k] = found;
      }
      continue;
    }
    if (cells.size() != width) {
      throw fail(line_no, 1, fmt::format("{} cells where the header has {}", cells.size(), width));
    }
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::string_view cell = cells[index[k]];
      const int column = static_cast<int>(cell.data() - line.data()) + 1;
      double v = std::numeric_limits<double>::quiet_NaN();
      if (!cell.empty()) {
        const char* first = cell.data();
        if (*first == '+') ++first;
        const auto [ptr, ec] = std::from_chars(first, cell.data() + cell.size(), v);
        if (ec == std::errc::result_out_of_range) {
          throw fail(line_no, column,
                     fmt::format("{} = '{}' is out of the range of a double", names[k], cell));
        }
        if (ec != std::errc() || ptr != cell.data() + cell.size()) {
          throw fail(line_no, column, fmt::format("{} = '{}' is not a number", names[k], cell));
        }
      }
      out.columns[k].push_back(v);
    }
    out.lines.push_back(line_no);
  }
  if (!have_header) throw fail(std::max(line_no, 1), 1, "empty file: expected a header line");
  if (out.lines.empty()) throw fail(line_no, 1, "no data row after the header");
  return out;
}

}  // namespace wavebuoy
