// HTML study reports (docs/guide/report.md): one self-contained HTML file for a run or a study,
// with interactive plots (plotly.js, embedded: the page opens offline), the configuration, the
// summary tables and the physical bounds.
//
// A report is built from the documents the commands write: simulate's --json summary and its
// --timeseries CSV, a sweep's CSV and manifest, a matrix's --json or CSV, aep's --json, pareto's
// and optimize's --json (with the front / history CSV), and the folder of `study paper`. The
// commands' --report FILE builds it from the same documents in memory, so `wavebuoy report` on
// the files a command wrote gives the same bytes as that command's --report. This layer knows
// those documents (JSON and CSV text), not the model.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace wavebuoy::report {

// One input document: a JSON object or a CSV table (wavebuoy's CSV: a header row, no quoting).
struct Document {
  std::string name;  // where it came from (a file name), for messages and captions
  bool is_json = false;
  nlohmann::json json;                         // when is_json
  std::vector<std::vector<std::string>> rows;  // when !is_json: the header row, then the data
};

// Parses `text` as the document named `name`: JSON when it starts with '{', otherwise CSV.
// Throws ConfigError "NAME: ..." when it is neither.
Document parse_document(const std::string& name, const std::string& text);

// Reads a file (or, for a `study paper` folder, the folder's study.json and CSVs) into the
// documents it holds. A sweep's manifest (FILE.csv.json) brings its CSV; a sweep CSV brings its
// manifest when it is beside it. Throws ConfigError naming the path.
std::vector<Document> read_documents(const std::string& path);

struct Table {
  std::string caption;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
};

// A plotly.js figure: its traces and layout, as plotly's JSON schema has them.
struct Plot {
  std::string title;
  nlohmann::json data = nlohmann::json::array();
  nlohmann::json layout = nlohmann::json::object();
};

struct Section {
  std::string title;
  std::vector<std::string> paragraphs;  // plain text (escaped)
  std::vector<Table> tables;
  std::vector<Plot> plots;
};

struct Report {
  std::string title;
  std::string kind;      // simulate, sweep, matrix, aep, pareto, optimize, study-paper
  std::string subtitle;  // one line under the title
  std::vector<Section> sections;
  nlohmann::json config;  // the effective (or base) configuration, nested as in the TOML file
  std::vector<std::string> sources;  // the documents' names
};

// The report of `docs`, whose kind is found from their content (a simulate summary, a sweep
// manifest, ...). Throws ConfigError when the documents are not the outputs of one run or study
// that wavebuoy knows, naming what was found.
Report build_report(const std::vector<Document>& docs);

// The page: one HTML file with plotly.js, the report's data and its script embedded; no network
// access when opened. Deterministic: the same report gives the same bytes.
std::string to_html(const Report& report);

// Builds the report of `docs` (with `title` when not empty) and writes its page to `path` with
// write_file_atomic; returns the report's kind. What `wavebuoy report`, the commands' --report and
// Python's wavebuoy.report call.
std::string write_report(const std::string& path, const std::vector<Document>& docs,
                         const std::string& title = "");

// The configuration as TOML text ([section] key = value), for the report's configuration panel.
std::string config_json_to_toml(const nlohmann::json& config);

// At most `max_points` points of a series for a plot: every point when there are no more; else,
// per bucket of consecutive samples, its smallest and largest value in time order (the envelope
// and the peaks survive). Returns the indices kept, increasing.
std::vector<std::size_t> decimate_min_max(const std::vector<double>& y, std::size_t max_points);

// The plotly.js that reports embed: its version string (e.g. "2.6.3").
std::string plotly_version();

}  // namespace wavebuoy::report
