// Files, at the bottom of the layers: every file is written atomically (temporary file in the
// same folder, then rename), so a failed or interrupted run never leaves a half-written result.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace wavebuoy {

// Writes `content` to `path` atomically. Throws IoError naming the path and the reason.
void write_file_atomic(const std::string& path, std::string_view content);

// A simple CSV text (no quoting, as wavebuoy writes it) as rows of cells; empty lines skipped.
std::vector<std::vector<std::string>> csv_rows(std::string_view csv);

// Reads a whole text file. Throws IoError.
std::string read_file(const std::string& path);

}  // namespace wavebuoy
