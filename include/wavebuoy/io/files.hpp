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

// Reads a whole input file given by the user (every reader of data files goes through it): a
// leading UTF-8 byte-order mark is dropped; a path that is a directory, missing or unreadable is
// bad input (ConfigError "LABEL PATH: is a directory" / "LABEL PATH: cannot read: REASON"), where
// `label` names where the path was given (an option or a configuration key; may be empty).
std::string read_text_input(const std::string& path, const std::string& label = "");

// `text` without a leading UTF-8 byte-order mark.
std::string_view without_bom(std::string_view text);

}  // namespace wavebuoy
