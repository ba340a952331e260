// The HTML page of a report (docs/guide/report.md): the documents it is read from, the page
// itself (plotly.js, the report's style, data and script embedded), the configuration as TOML.
#include "wavebuoy/report/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string_view>

#include "report_assets.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/files.hpp"
#include "wavebuoy/version.hpp"

namespace wavebuoy::report {

namespace {

namespace fs = std::filesystem;

ConfigError document_error(const std::string& name, const std::string& message) {
  return ConfigError(SourceLocation{name}, "", message);
}

std::string html_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// JSON text that can stand inside a <script> element: every '<' (only ever inside a string in
// JSON) as its \u003c escape, so that no "</script" or "<!--" can end or change the element.
std::string script_safe_json(const nlohmann::json& j) {
  const std::string text = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

// A TOML value of a JSON scalar or array.
std::string toml_value(const nlohmann::json& v) {
  if (v.is_string()) return nlohmann::json(v.get<std::string>()).dump();  // a basic string
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    std::string s = v.dump();
    // TOML floats need a '.' or an exponent: nlohmann prints 2.0 as "2.0" already.
    if (s.find_first_of(".eE") == std::string::npos) s += ".0";
    return s;
  }
  if (v.is_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i != 0) s += ", ";
      s += toml_value(v[i]);
    }
    return s + "]";
  }
  return nlohmann::json(v.dump()).dump();  // an inline table as its JSON text, quoted
}

void toml_table(const nlohmann::json& table, const std::string& prefix, std::string& out) {
  std::vector<std::string> subtables;
  for (auto it = table.begin(); it != table.end(); ++it) {
    if (it.value().is_object()) {
      subtables.push_back(it.key());
      continue;
    }
    if (it.value().is_null()) {  // an optional key left unset (e.g. sim.initial_z)
      out += fmt::format("# {} is unset\n", it.key());
      continue;
    }
    out += fmt::format("{} = {}\n", it.key(), toml_value(it.value()));
  }
  for (const std::string& key : subtables) {
    const std::string name = prefix.empty() ? key : prefix + "." + key;
    out += fmt::format("\n[{}]\n", name);
    toml_table(table.at(key), name, out);
  }
}

void append_table(const Table& t, std::string& out) {
  out += "<div class=\"table-wrap\"><table>";
  if (!t.caption.empty()) out += "<caption>" + html_escape(t.caption) + "</caption>";
  out += "<thead><tr>";
  for (const std::string& c : t.columns) out += "<th>" + html_escape(c) + "</th>";
  out += "</tr></thead><tbody>";
  for (const auto& row : t.rows) {
    out += "<tr>";
    for (const std::string& cell : row) out += "<td>" + html_escape(cell) + "</td>";
    out += "</tr>";
  }
  out += "</tbody></table></div>\n";
}

}  // namespace

Document parse_document(const std::string& name, const std::string& text) {
  Document doc;
  doc.name = name;
  const std::string_view body = without_bom(text);
  const auto first = body.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) throw document_error(name, "empty document");
  if (body[first] == '{') {
    doc.is_json = true;
    try {
      doc.json = nlohmann::json::parse(body);
    } catch (const nlohmann::json::parse_error& e) {
      throw document_error(name, fmt::format("not valid JSON: {}", e.what()));
    }
    return doc;
  }
  doc.rows = csv_rows(body);
  for (auto& row : doc.rows) {
    for (std::string& cell : row) {
      if (!cell.empty() && cell.back() == '\r') cell.pop_back();
    }
  }
  if (doc.rows.empty() || doc.rows.front().empty())
    throw document_error(name, "neither a JSON object nor a CSV table with a header");
  const std::size_t width = doc.rows.front().size();
  for (std::size_t i = 1; i < doc.rows.size(); ++i) {
    if (doc.rows[i].size() != width) {
      throw document_error(name, fmt::format("CSV row {} has {} cells, the header has {}", i + 1,
                                             doc.rows[i].size(), width));
    }
  }
  return doc;
}

std::vector<Document> read_documents(const std::string& path) {
  std::error_code ec;
  std::vector<Document> docs;
  if (fs::is_directory(path, ec)) {
    // A study's folder (`study paper`, `study controls`): study.json and the CSVs it names.
    const fs::path dir(path);
    const fs::path study = dir / "study.json";
    if (!fs::exists(study, ec)) {
      throw document_error(path, "a folder that is not a study's output (no study.json)");
    }
    docs.push_back(parse_document("study.json", read_text_input(study.string(), "report")));
    // The curves' CSVs that study.json names, and the joint grid's when it was run.
    std::vector<std::string> csvs;
    const char* list = docs.front().is_json && docs.front().json.contains("curves")  ? "curves"
                       : docs.front().is_json && docs.front().json.contains("cases") ? "cases"
                                                                                     : nullptr;
    if (list != nullptr && docs.front().json[list].is_array()) {
      for (const nlohmann::json& c : docs.front().json[list]) {
        if (c.is_object() && c.contains("csv") && c["csv"].is_string()) {
          csvs.push_back(fs::path(c["csv"].get<std::string>()).filename().string());
        }
      }
    }
    csvs.emplace_back("joint_grid.csv");
    for (const std::string& csv : csvs) {
      const fs::path p = dir / csv;
      if (fs::exists(p, ec)) docs.push_back(parse_document(csv, read_text_input(p.string())));
    }
    return docs;
  }
  docs.push_back(parse_document(path, read_text_input(path, "report")));
  const Document& doc = docs.front();
  // A sweep's manifest names its CSV (beside it); a sweep CSV has its manifest beside it.
  if (doc.is_json && doc.json.contains("grid") && doc.json.contains("csv") &&
      doc.json["csv"].is_string()) {
    const fs::path csv =
        fs::path(path).parent_path() / fs::path(doc.json["csv"].get<std::string>()).filename();
    if (!fs::exists(csv, ec)) {
      throw document_error(
          path, fmt::format("the sweep's CSV '{}' is not beside its manifest", csv.string()));
    }
    docs.push_back(parse_document(csv.string(), read_text_input(csv.string(), "report")));
  } else if (!doc.is_json && doc.rows.front().size() >= 2 && doc.rows.front()[0] == "hs_m" &&
             doc.rows.front()[1] == "te_s") {
    // A matrix CSV: its JSON (FILE.json for FILE.csv, with the configuration) when beside it.
    const fs::path json = fs::path(path).replace_extension(".json");
    if (fs::exists(json, ec)) {
      Document matrix = parse_document(json.string(), read_text_input(json.string()));
      if (matrix.is_json && matrix.json.contains("bins")) docs.front() = std::move(matrix);
    }
  } else if (!doc.is_json && fs::exists(path + ".json", ec)) {
    Document manifest = parse_document(path + ".json", read_text_input(path + ".json"));
    if (manifest.is_json && manifest.json.contains("grid")) {
      docs.insert(docs.begin(), std::move(manifest));
    }
  }
  return docs;
}

std::string write_report(const std::string& path, const std::vector<Document>& docs,
                         const std::string& title) {
  Report r = build_report(docs);
  if (!title.empty()) r.title = title;
  write_file_atomic(path, to_html(r));
  return r.kind;
}

std::string config_json_to_toml(const nlohmann::json& config) {
  std::string out;
  if (!config.is_object()) return out;
  toml_table(config, "", out);
  if (!out.empty() && out.front() == '\n') out.erase(0, 1);
  return out;
}

std::vector<std::size_t> decimate_min_max(const std::vector<double>& y, std::size_t max_points) {
  std::vector<std::size_t> keep;
  const std::size_t n = y.size();
  if (n <= max_points || max_points < 4) {
    keep.resize(n);
    for (std::size_t i = 0; i < n; ++i) keep[i] = i;
    return keep;
  }
  const std::size_t buckets = max_points / 2;
  keep.reserve(2 * buckets + 2);
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t lo = b * n / buckets;
    const std::size_t hi = (b + 1) * n / buckets;
    if (lo >= hi) continue;
    std::size_t imin = lo;
    std::size_t imax = lo;
    for (std::size_t i = lo; i < hi; ++i) {
      // NaN never wins a comparison: a bucket of NaN keeps its first sample.
      if (y[i] < y[imin]) imin = i;
      if (y[i] > y[imax]) imax = i;
    }
    keep.push_back(std::min(imin, imax));
    if (imin != imax) keep.push_back(std::max(imin, imax));
  }
  if (keep.back() != n - 1) keep.push_back(n - 1);
  if (keep.front() != 0) keep.insert(keep.begin(), 0);
  return keep;
}

std::string plotly_version() {
  const std::string_view js = assets::plotly_js();
  const auto at = js.find("plotly.js v");
  if (at == std::string_view::npos) return "unknown";
  const auto start = at + 11;
  const auto end = js.find_first_of(" \r\n*", start);
  return std::string(js.substr(start, end - start));
}

std::string to_html(const Report& report) {
  std::string out;
  const std::string_view plotly = assets::plotly_js();
  out.reserve(plotly.size() + 200000);
  const std::string title = html_escape(report.title);
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  out += fmt::format("<meta name=\"generator\" content=\"wavebuoy {}\">\n", version_string);
  out += fmt::format("<title>{}</title>\n<style>\n", title);
  out += assets::report_css();
  out += "</style>\n<script>\n";
  out += plotly;
  out += "\n</script>\n</head>\n";
  out += fmt::format("<body data-wb-kind=\"{}\">\n<header>\n<h1>{}</h1>\n",
                     html_escape(report.kind), title);
  if (!report.subtitle.empty()) {
    out += fmt::format("<p class=\"subtitle\">{}</p>\n", html_escape(report.subtitle));
  }
  std::string sources;
  for (std::size_t i = 0; i < report.sources.size(); ++i) {
    if (i != 0) sources += ", ";
    sources += "<code>" + html_escape(report.sources[i]) + "</code>";
  }
  out += fmt::format("<p class=\"meta\">wavebuoy {} report ({}){}</p>\n</header>\n", version_string,
                     html_escape(report.kind), sources.empty() ? "" : " of " + sources);

  out += "<nav><ul>\n";
  for (std::size_t s = 0; s < report.sections.size(); ++s) {
    out += fmt::format("<li><a href=\"#section-{}\">{}</a></li>\n", s + 1,
                       html_escape(report.sections[s].title));
  }
  if (!report.config.is_null()) out += "<li><a href=\"#configuration\">Configuration</a></li>\n";
  out += "</ul></nav>\n<main>\n";

  nlohmann::json figures = nlohmann::json::array();
  for (std::size_t s = 0; s < report.sections.size(); ++s) {
    const Section& section = report.sections[s];
    out += fmt::format("<section id=\"section-{}\">\n<h2>{}</h2>\n", s + 1,
                       html_escape(section.title));
    for (const std::string& p : section.paragraphs) out += "<p>" + html_escape(p) + "</p>\n";
    for (const Plot& plot : section.plots) {
      out += fmt::format(
          "<div class=\"plot\" id=\"wb-plot-{}\" role=\"img\" aria-label=\"{}\"></div>\n",
          figures.size(), html_escape(plot.title));
      figures.push_back({{"title", plot.title}, {"data", plot.data}, {"layout", plot.layout}});
    }
    for (const Table& t : section.tables) append_table(t, out);
    out += "</section>\n";
  }
  if (!report.config.is_null()) {
    out += "<section id=\"configuration\">\n<h2>Configuration</h2>\n";
    out +=
        "<p>The configuration of the run, as a TOML file that <code>wavebuoy simulate --config"
        "</code> reads.</p>\n<pre class=\"config\">";
    out += html_escape(config_json_to_toml(report.config));
    out += "</pre>\n</section>\n";
  }
  out += "</main>\n<footer>";
  out += fmt::format(
      "Made by wavebuoy {}. Plots: plotly.js {} (MIT licence), embedded, so this page needs no "
      "network.",
      version_string, html_escape(plotly_version()));
  out += "</footer>\n<script type=\"application/json\" id=\"wb-figures\">";
  out += script_safe_json(figures);
  out += "</script>\n<script>\n";
  out += assets::report_js();
  out += "</script>\n</body>\n</html>\n";
  return out;
}

}  // namespace wavebuoy::report
