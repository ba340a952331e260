// What a report shows for each kind of run or study (docs/guide/report.md): the kind found from
// the documents, then its sections, tables and plotly figures.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string_view>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/report/report.hpp"

namespace wavebuoy::report {

namespace {

using nlohmann::json;

// Time series longer than this are drawn with decimate_min_max (per-bucket min and max).
constexpr std::size_t kMaxPlotPoints = 20000;
// Tables longer than this show their best rows only (the file has all of them).
constexpr std::size_t kMaxTableRows = 200;

const char* const kPowerKey = "mean_electrical_power_w";

ConfigError report_error(const std::string& where, const std::string& message) {
  return ConfigError(SourceLocation{where}, "", message);
}

// A number of a JSON object, when it is there and a number.
std::optional<double> number(const json& j, const char* key) {
  if (!j.is_object()) return std::nullopt;
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

// A number rounded to 6 significant digits, for plot data: shorter JSON, nothing visible lost.
json round6(double x) {
  if (!std::isfinite(x)) return nullptr;  // plotly leaves a gap
  if (x == 0.0) return 0.0;
  return std::strtod(fmt::format("{:.6g}", x).c_str(), nullptr);
}

json rounded(const std::vector<double>& v) {
  json a = json::array();
  for (const double x : v) a.push_back(round6(x));
  return a;
}

std::string format_value(double x) {
  if (!std::isfinite(x)) return fmt::format("{}", x);
  const double a = std::fabs(x);
  if (a != 0.0 && (a >= 1e7 || a < 1e-3)) return fmt::format("{:.4g}", x);
  if (a >= 1000) return fmt::format("{:.1f}", x);
  return fmt::format("{:.4g}", x);
}

std::string cell_of(const json& v) {
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number()) return format_value(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_null()) return "";
  return v.dump();
}

double parse_cell(const std::string& s) {
  if (s.empty()) return std::numeric_limits<double>::quiet_NaN();
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (end == s.c_str()) return std::numeric_limits<double>::quiet_NaN();
  return x;
}

// A CSV document as columns of numbers (cells that are not numbers are NaN).
struct Columns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;     // values[column][row]
  std::vector<std::vector<std::string>> text;  // the cells, row-major (header excluded)

  explicit Columns(const Document& doc) {
    names = doc.rows.front();
    values.assign(names.size(), {});
    for (std::size_t r = 1; r < doc.rows.size(); ++r) {
      text.push_back(doc.rows[r]);
      for (std::size_t c = 0; c < names.size(); ++c)
        values[c].push_back(parse_cell(doc.rows[r][c]));
    }
  }
  [[nodiscard]] std::size_t rows() const { return text.size(); }
  [[nodiscard]] std::optional<std::size_t> find(std::string_view name) const {
    for (std::size_t c = 0; c < names.size(); ++c)
      if (names[c] == name) return c;
    return std::nullopt;
  }
  [[nodiscard]] const std::vector<double>& at(std::string_view name, const std::string& doc) const {
    const auto c = find(name);
    if (!c) throw report_error(doc, fmt::format("no column '{}'", name));
    return values[*c];
  }
};

// The unit and label of a summary key, from its suffix.
struct Label {
  std::string text;
  std::string unit;
};

Label label_of(const std::string& key) {
  static const std::map<std::string, Label, std::less<>> known = {
      {"mean_electrical_power_w", {"mean electrical power", "W"}},
      {"electrical_energy_j", {"electrical energy", "J"}},
      {"mean_generator_input_w", {"mean generator input", "W"}},
      {"generator_efficiency", {"generator efficiency", "-"}},
      {"absorbed_energy_j", {"absorbed by the drivetrain", "J"}},
      {"mean_absorbed_power_w", {"mean absorbed power", "W"}},
      {"peak_tension_n", {"peak cable tension", "N"}},
      {"mean_tension_n", {"mean cable tension", "N"}},
      {"mean_rpm", {"mean shaft speed", "RPM"}},
      {"peak_rpm", {"peak shaft speed", "RPM"}},
      {"coupled_fraction", {"time coupled", "-"}},
      {"stuck_fraction", {"time stuck", "-"}},
      {"loaded_fraction", {"time loaded (mean load fraction)", "-"}},
      {"sliding_fraction", {"time sliding", "-"}},
      {"energy_balance_residual", {"energy-balance residual", "-"}},
      {"z_equilibrium_m", {"static equilibrium above still water", "m"}},
      {"energy_flux_w_per_m", {"wave energy flux", "W/m"}},
      {"wavelength_m", {"wavelength", "m"}},
      {"capture_width_bound_w", {"capture-width limit", "W"}},
      {"budal_bound_w", {"Budal's bound", "W"}},
      {"absorbed_to_budal", {"absorbed power / Budal's bound", "-"}},
      {"peak_reynolds", {"peak Reynolds number", "-"}},
      {"steps", {"integrator steps", "-"}},
      {"rhs_evaluations", {"right-hand-side evaluations", "-"}},
      {"mean_radiated_power_w", {"mean radiated power", "W"}},
      {"radiated_energy_j", {"radiated energy", "J"}},
      {"mean_pto_power_w", {"mean PTO power", "W"}},
      {"pto_energy_j", {"PTO energy", "J"}},
      {"mean_power_w", {"mean electrical power", "W"}},
      {"std_power_w", {"spread over seeds (standard deviation)", "W"}},
      {"capture_width_m", {"capture width", "m"}},
      {"capture_width_ratio", {"capture width ratio", "-"}},
      {"aep_kwh", {"annual energy production", "kWh"}},
      {"mean_flux_w_per_m", {"mean wave energy flux", "W/m"}},
      {"outside_share", {"share of sea states outside the matrix", "-"}},
  };
  const auto it = known.find(key);
  if (it != known.end()) return it->second;
  auto ends = [&](std::string_view suffix) {
    return key.size() > suffix.size() &&
           key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  const auto strip = [&](std::size_t n) { return key.substr(0, key.size() - n); };
  if (ends("_w")) return {strip(2), "W"};
  if (ends("_j")) return {strip(2), "J"};
  if (ends("_n")) return {strip(2), "N"};
  if (ends("_m")) return {strip(2), "m"};
  if (ends("_s")) return {strip(2), "s"};
  if (ends("_kwh")) return {strip(4), "kWh"};
  return {key, "-"};
}

std::string axis_title(const std::string& key) {
  const Label l = label_of(key);
  return l.unit == "-" ? l.text : fmt::format("{} [{}]", l.text, l.unit);
}

// The units of the configuration keys a study varies (the schema's, for the keys studies vary
// most; others are shown by name).
std::string key_title(const std::string& key) {
  static const std::map<std::string, std::string, std::less<>> units = {
      {"pto.inertia", "kg m²"},
      {"pto.gear_ratio", "-"},
      {"control.threshold_rpm", "RPM"},
      {"buoy.radius", "m"},
      {"buoy.mass", "kg"},
      {"pto.sprocket_radius", "m"},
      {"pto.damping", "N s/m"},
      {"pto.stiffness", "N/m"},
      {"wave.amplitude", "m"},
      {"wave.frequency", "Hz"},
      {"wave.hs", "m"},
      {"wave.tp", "s"},
      {"pto.friction", "N m"},
      {"control.hysteresis_rpm", "RPM"}};
  const auto it = units.find(key);
  if (it == units.end() || it->second == "-") return key;
  return fmt::format("{} [{}]", key, it->second);
}

// A table of the numeric top-level keys of `j` in `order` first, then the others (sorted), each
// with its label and unit; keys in `skip` are left out.
Table metric_table(const json& j, const std::vector<std::string>& order,
                   const std::set<std::string, std::less<>>& skip, const std::string& caption) {
  Table t;
  t.caption = caption;
  t.columns = {"quantity", "value", "unit", "key"};
  std::set<std::string, std::less<>> done;
  auto add = [&](const std::string& key) {
    if (done.count(key) != 0 || skip.count(key) != 0) return;
    const auto it = j.find(key);
    if (it == j.end() || !it->is_number()) return;
    done.insert(key);
    const Label l = label_of(key);
    t.rows.push_back({l.text, cell_of(*it), l.unit, key});
  };
  for (const std::string& k : order) add(k);
  for (auto it = j.begin(); it != j.end(); ++it) add(it.key());
  return t;
}

// A line (or markers) trace.
json trace(const std::vector<double>& x, const std::vector<double>& y, const std::string& name,
           const std::string& mode = "lines") {
  return {
      {"type", "scatter"}, {"mode", mode}, {"name", name}, {"x", rounded(x)}, {"y", rounded(y)}};
}

json axis(const std::string& title) {
  return {{"title", {{"text", title}}}, {"zeroline", false}, {"automargin", true}};
}

// A heat map trace of z[iy][ix] over the axes x and y.
json heatmap(const std::vector<double>& x, const std::vector<double>& y,
             const std::vector<std::vector<double>>& z, const std::string& colorbar,
             const std::string& hover) {
  json rows = json::array();
  for (const auto& row : z) rows.push_back(rounded(row));
  return {{"type", "heatmap"},
          {"x", rounded(x)},
          {"y", rounded(y)},
          {"z", rows},
          {"colorscale", "Viridis"},
          {"colorbar", {{"title", {{"text", colorbar}}}}},
          {"hovertemplate", hover + "<extra></extra>"}};
}

std::vector<double> sorted_unique(const std::vector<double>& v) {
  std::vector<double> u;
  for (const double x : v)
    if (std::isfinite(x)) u.push_back(x);
  std::sort(u.begin(), u.end());
  u.erase(std::unique(u.begin(), u.end()), u.end());
  return u;
}

std::size_t index_of(const std::vector<double>& sorted, double x) {
  return static_cast<std::size_t>(std::lower_bound(sorted.begin(), sorted.end(), x) -
                                  sorted.begin());
}

// The largest value of `out` in each cell of (x, y) over every other column: the heat map of a
// grid of two or more axes.
std::vector<std::vector<double>> max_grid(const std::vector<double>& xs,
                                          const std::vector<double>& ys,
                                          const std::vector<double>& x,
                                          const std::vector<double>& y,
                                          const std::vector<double>& out) {
  std::vector<std::vector<double>> z(
      ys.size(), std::vector<double>(xs.size(), std::numeric_limits<double>::quiet_NaN()));
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || !std::isfinite(out[i])) continue;
    double& cell = z[index_of(ys, y[i])][index_of(xs, x[i])];
    if (!std::isfinite(cell) || out[i] > cell) cell = out[i];
  }
  return z;
}

// The largest value of `out` per value of `x` over every other column.
std::vector<double> max_curve(const std::vector<double>& xs, const std::vector<double>& x,
                              const std::vector<double>& out) {
  std::vector<double> best(xs.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(out[i])) continue;
    double& b = best[index_of(xs, x[i])];
    if (!std::isfinite(b) || out[i] > b) b = out[i];
  }
  return best;
}

// The rows of `cols` as a table, best first by `rank_by` (largest first) when given, at most
// kMaxTableRows of them, with the columns `show`.
Table rows_table(const Columns& cols, const std::vector<std::string>& show,
                 const std::optional<std::size_t>& rank_by, const std::string& caption) {
  Table t;
  std::vector<std::size_t> columns;
  for (const std::string& name : show) {
    if (const auto c = cols.find(name)) {
      columns.push_back(*c);
      t.columns.push_back(cols.names[*c].find('.') != std::string::npos ? key_title(name)
                                                                        : axis_title(name));
    }
  }
  std::vector<std::size_t> order(cols.rows());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  if (rank_by) {
    const auto& v = cols.values[*rank_by];
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      const double va = std::isfinite(v[a]) ? v[a] : -std::numeric_limits<double>::infinity();
      const double vb = std::isfinite(v[b]) ? v[b] : -std::numeric_limits<double>::infinity();
      return va > vb;
    });
  }
  const std::size_t shown = std::min(order.size(), kMaxTableRows);
  t.caption = shown < order.size()
                  ? fmt::format("{} (the best {} of {} rows; the file has all of them)", caption,
                                shown, order.size())
                  : caption;
  for (std::size_t r = 0; r < shown; ++r) {
    std::vector<std::string> row;
    for (const std::size_t c : columns) {
      const double x = cols.values[c][order[r]];
      row.push_back(std::isfinite(x) ? format_value(x) : cols.text[order[r]][c]);
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

// "regular wave A = 1 m, F = 0.2 Hz | buoy R = 0.5 m, m = 200 kg | I = 0.1 kg m², ..." (without
// the sea when `with_sea` is false: a matrix's or a site's runs each have their own).
std::string describe_case(const json& config, bool with_sea = true) {
  if (!config.is_object()) return "";
  const json& wave = config.value("wave", json::object());
  const json& buoy = config.value("buoy", json::object());
  const json& pto = config.value("pto", json::object());
  const json& control = config.value("control", json::object());
  std::string sea;
  const std::string type = wave.value("type", std::string("regular"));
  if (type == "regular") {
    sea = fmt::format("regular wave A = {} m, F = {} Hz", cell_of(wave.value("amplitude", json())),
                      cell_of(wave.value("frequency", json())));
  } else {
    sea = fmt::format("{} sea Hs = {} m, Tp = {} s", type, cell_of(wave.value("hs", json())),
                      cell_of(wave.value("tp", json())));
  }
  std::string drive;
  if (pto.value("type", std::string("chain")) == "chain") {
    drive = fmt::format("I = {} kg m², GR = {}, L = {} RPM", cell_of(pto.value("inertia", json())),
                        cell_of(pto.value("gear_ratio", json())),
                        cell_of(control.value("threshold_rpm", json())));
  } else {
    drive = fmt::format("linear PTO, damping {} N s/m", cell_of(pto.value("damping", json())));
  }
  // docs/model.md §18: a hull other than the sphere by its shape and dimensions (the sphere's text
  // as before).
  const std::string shape = buoy.value("shape", std::string("sphere"));
  std::string hull = fmt::format("R = {} m", cell_of(buoy.value("radius", json())));
  if (shape == "cylinder") {
    hull = fmt::format("cylinder R = {} m, H = {} m", cell_of(buoy.value("radius", json())),
                       cell_of(buoy.value("height", json())));
  } else if (shape == "profile") {
    const json& points = buoy.value("profile", json());
    hull = points.is_array() && !points.empty()
               ? fmt::format("profile of {} points", points.size())
               : fmt::format("profile {}", cell_of(buoy.value("profile_file", json())));
  }
  const std::string body =
      fmt::format("buoy {}, m = {} kg | {}", hull, cell_of(buoy.value("mass", json())), drive);
  return with_sea ? sea + " | " + body : body;
}

// ---- simulate ----------------------------------------------------------------------------------

void add_timeseries(Report& r, const Document& csv) {
  const Columns cols(csv);
  for (const char* need : {"t", "eta", "z", "rpm", "tension", "p_e", "mode"}) {
    if (!cols.find(need)) {
      throw report_error(csv.name, fmt::format("not a time series of `simulate --timeseries`: no "
                                               "column '{}'",
                                               need));
    }
  }
  const auto& t = cols.at("t", csv.name);
  const auto pick = [&](const std::vector<double>& y) {
    const auto keep = decimate_min_max(y, kMaxPlotPoints);
    std::vector<double> xs;
    std::vector<double> ys;
    xs.reserve(keep.size());
    ys.reserve(keep.size());
    for (const std::size_t i : keep) {
      xs.push_back(t[i]);
      ys.push_back(y[i]);
    }
    return std::pair{xs, ys};
  };
  // The drivetrain's mode as a number (stuck 0, free 1, coupled 2, sliding 3).
  const std::vector<std::string> modes = {"stuck", "free", "coupled", "sliding"};
  const std::size_t mode_col = *cols.find("mode");
  std::vector<double> mode(cols.rows());
  for (std::size_t i = 0; i < cols.rows(); ++i) {
    const auto it = std::find(modes.begin(), modes.end(), cols.text[i][mode_col]);
    mode[i] = it == modes.end() ? std::numeric_limits<double>::quiet_NaN()
                                : static_cast<double>(it - modes.begin());
  }
  struct Panel {
    std::vector<std::pair<std::string, std::string>> series;  // column, legend name
    std::string title;
  };
  std::vector<Panel> panels = {
      {{{"eta", "wave elevation η"}, {"z", "buoy height z"}}, "η, z [m]"},
      {{{"rpm", "shaft speed"}}, "shaft [RPM]"},
      {{{"tension", "cable tension"}}, "tension [N]"},
      {{{"p_e", "electrical power"}}, "power [W]"},
  };
  if (const auto load = cols.find("load")) {
    const auto& c = cols.values[*load];
    const auto [lo, hi] = std::minmax_element(c.begin(), c.end());
    if (lo != c.end() && *lo != *hi)
      panels.push_back({{{"load", "load fraction c"}}, "load c [-]"});
  }
  Plot plot;
  plot.title = "Time series";
  const std::size_t n = panels.size() + 1;
  json layout = {
      {"height", 160 * n + 120},
      {"showlegend", true},
      {"legend",
       {{"orientation", "h"}, {"y", 1.0}, {"yanchor", "bottom"}, {"x", 1}, {"xanchor", "right"}}},
      {"xaxis", axis("t [s]")}};
  layout["xaxis"]["anchor"] = fmt::format("y{}", n);  // the time axis under the last panel
  const double gap = 0.03;
  const double h = (1.0 - gap * static_cast<double>(n - 1)) / static_cast<double>(n);
  for (std::size_t p = 0; p <= panels.size(); ++p) {
    const std::string yname = p == 0 ? "yaxis" : fmt::format("yaxis{}", p + 1);
    const std::string yref = p == 0 ? "y" : fmt::format("y{}", p + 1);
    const double top = 1.0 - static_cast<double>(p) * (h + gap);
    json ax = axis(p < panels.size() ? panels[p].title : "mode");
    ax["domain"] = {round6(top - h), round6(top)};
    if (p == panels.size()) {
      ax["tickvals"] = {0, 1, 2, 3};
      ax["ticktext"] = modes;
      ax["range"] = {-0.5, 3.5};
      auto [xs, ys] = pick(mode);
      json tr = trace(xs, ys, "drivetrain mode");
      tr["line"] = {{"shape", "hv"}};
      tr["yaxis"] = yref;
      plot.data.push_back(tr);
    } else {
      for (const auto& [column, name] : panels[p].series) {
        auto [xs, ys] = pick(cols.at(column, csv.name));
        json tr = trace(xs, ys, name);
        tr["yaxis"] = yref;
        plot.data.push_back(tr);
      }
    }
    layout[yname] = ax;
  }
  plot.layout = layout;
  Section s;
  s.title = "Time series";
  s.paragraphs.push_back(fmt::format(
      "{} samples from t = {} s to {} s. Drag to zoom (the panels share the time axis), "
      "double-click to reset.{}",
      cols.rows(), format_value(t.front()), format_value(t.back()),
      cols.rows() > kMaxPlotPoints
          ? fmt::format(" The plot keeps the smallest and largest value of each of {} buckets, "
                        "so peaks are drawn; the CSV has every sample.",
                        kMaxPlotPoints / 2)
          : ""));
  s.plots.push_back(std::move(plot));
  r.sections.push_back(std::move(s));
}

Report simulate_report(const Document& summary, const Document* series) {
  const json& j = summary.json;
  Report r;
  r.kind = "simulate";
  r.title = "wavebuoy simulate";
  r.config = j.value("config", json());
  std::string window;
  if (j.contains("window_s") && j["window_s"].is_array() && j["window_s"].size() == 2) {
    window = fmt::format(", averaged over {}–{} s", cell_of(j["window_s"][0]),
                         cell_of(j["window_s"][1]));
  }
  r.subtitle = fmt::format("{} | {} scheme{}", describe_case(r.config),
                           j.value("scheme", std::string("?")), window);
  static const std::set<std::string, std::less<>> bound_keys = {
      "energy_flux_w_per_m", "wavelength_m", "capture_width_bound_w", "budal_bound_w",
      "absorbed_to_budal"};
  {
    Section s;
    s.title = "Summary";
    s.paragraphs.push_back("Means and peaks over the averaging window (docs/model.md §6).");
    s.tables.push_back(metric_table(
        j,
        {"mean_electrical_power_w", "electrical_energy_j", "mean_generator_input_w",
         "generator_efficiency", "absorbed_energy_j", "mean_absorbed_power_w", "peak_tension_n",
         "mean_tension_n", "mean_rpm", "peak_rpm", "coupled_fraction", "stuck_fraction",
         "loaded_fraction", "sliding_fraction", "energy_balance_residual", "z_equilibrium_m"},
        bound_keys, "Summary"));
    r.sections.push_back(std::move(s));
  }
  if (series != nullptr) add_timeseries(r, *series);
  if (j.contains("energy_balance") && j["energy_balance"].is_object()) {
    Section s;
    s.title = "Energy balance";
    s.paragraphs.push_back(
        "Each term of the energy balance over the window [J] (docs/model.md §6); the residual is "
        "what the terms leave unexplained, relative to the largest.");
    Table t = metric_table(j["energy_balance"], {}, {}, "Energy balance [J]");
    s.tables.push_back(t);
    Plot p;
    p.title = "Energy balance [J]";
    json names = json::array();
    json values = json::array();
    for (const auto& row : t.rows) {
      names.push_back(row[3]);
      values.push_back(round6(j["energy_balance"][row[3]].get<double>()));
    }
    p.data.push_back({{"type", "bar"}, {"x", names}, {"y", values}, {"name", "energy"}});
    p.layout = {{"yaxis", axis("energy [J]")}, {"height", 380}};
    s.plots.push_back(p);
    r.sections.push_back(std::move(s));
  }
  {
    Section s;
    s.title = "Physical bounds";
    s.paragraphs.push_back(
        "The wave's energy flux and the bounds on what a body can absorb from it (docs/model.md "
        "§9): the capture-width limit Jλ/2π and Budal's bound.");
    s.tables.push_back(metric_table(j,
                                    {"energy_flux_w_per_m", "wavelength_m", "capture_width_bound_w",
                                     "budal_bound_w", "absorbed_to_budal"},
                                    {}, "Bounds"));
    s.tables.back().rows.erase(
        std::remove_if(s.tables.back().rows.begin(), s.tables.back().rows.end(),
                       [](const auto& row) { return bound_keys.count(row[3]) == 0; }),
        s.tables.back().rows.end());
    const auto absorbed = number(j, "mean_absorbed_power_w");
    const auto electrical = number(j, kPowerKey);
    const auto budal = number(j, "budal_bound_w");
    const auto cw = number(j, "capture_width_bound_w");
    if (absorbed && electrical && budal && cw && *budal > 0 && *cw > 0) {
      Plot p;
      p.title = "Power against the bounds [W] (log scale)";
      p.data.push_back(
          {{"type", "bar"},
           {"x", {"mean electrical", "mean absorbed", "Budal's bound", "capture-width limit"}},
           {"y", {round6(*electrical), round6(*absorbed), round6(*budal), round6(*cw)}},
           {"marker", {{"color", {"#0b5fa5", "#3b8bd0", "#c0504d", "#9bbb59"}}}}});
      p.layout = {{"yaxis", {{"type", "log"}, {"title", {{"text", "power [W]"}}}}},
                  {"height", 380}};
      s.plots.push_back(p);
    }
    r.sections.push_back(std::move(s));
  }
  if (j.contains("events") && j["events"].is_object()) {
    Section s;
    s.title = "Events";
    s.paragraphs.push_back(
        "Switching events of the drivetrain located during the run (docs/model.md §5).");
    Table t;
    t.caption = "Events";
    t.columns = {"event", "count"};
    for (auto it = j["events"].begin(); it != j["events"].end(); ++it) {
      t.rows.push_back({it.key(), cell_of(it.value())});
    }
    s.tables.push_back(t);
    r.sections.push_back(std::move(s));
  }
  return r;
}

// ---- sweep -------------------------------------------------------------------------------------

Report sweep_report(const Document& manifest, const Document& csv) {
  const json& m = manifest.json;
  const Columns cols(csv);
  Report r;
  r.kind = "sweep";
  r.title = "wavebuoy sweep";
  r.config = m.value("base_config", json());
  std::vector<std::string> keys;
  Section grid;
  grid.title = "Grid";
  Table axes;
  axes.caption = "The varied keys";
  axes.columns = {"key", "spec", "values", "first", "last"};
  for (const json& a : m.at("grid")) {
    const std::string key = a.value("key", std::string());
    keys.push_back(key);
    axes.rows.push_back({key, a.value("spec", std::string()), cell_of(a.value("count", json())),
                         cell_of(a.value("first", json())), cell_of(a.value("last", json()))});
  }
  grid.tables.push_back(axes);
  r.subtitle = fmt::format(
      "{} cases over {} | base case: {}", cols.rows(),
      [&] {
        std::string s;
        for (std::size_t i = 0; i < keys.size(); ++i) s += (i ? " × " : "") + keys[i];
        return s;
      }(),
      describe_case(r.config));
  r.sections.push_back(std::move(grid));

  const auto power = cols.find(kPowerKey);
  Section plots;
  plots.title = "Results";
  if (power) {
    const auto& p = cols.values[*power];
    const auto tension = cols.find("peak_tension_n");
    if (keys.size() == 1) {
      const auto& x = cols.at(keys[0], csv.name);
      Plot plot;
      plot.title = fmt::format("Mean electrical power against {}", keys[0]);
      plot.data.push_back(trace(x, p, "mean electrical power", "lines+markers"));
      plot.layout = {{"xaxis", axis(key_title(keys[0]))},
                     {"yaxis", axis("mean electrical power [W]")}};
      if (tension) {
        json tr = trace(x, cols.values[*tension], "peak cable tension", "lines+markers");
        tr["yaxis"] = "y2";
        tr["line"] = {{"dash", "dot"}};
        plot.data.push_back(tr);
        json y2 = axis("peak cable tension [N]");
        y2["overlaying"] = "y";
        y2["side"] = "right";
        plot.layout["yaxis2"] = y2;
        plot.layout["legend"] = {{"orientation", "h"}, {"y", -0.2}};
      }
      plots.plots.push_back(plot);
    } else {
      const auto& x = cols.at(keys[0], csv.name);
      const auto& y = cols.at(keys[1], csv.name);
      const auto xs = sorted_unique(x);
      const auto ys = sorted_unique(y);
      Plot plot;
      plot.title =
          keys.size() == 2
              ? fmt::format("Mean electrical power over {} and {} [W]", keys[0], keys[1])
              : fmt::format("Largest mean electrical power over the other keys, by {} and {} [W]",
                            keys[0], keys[1]);
      plot.data.push_back(
          heatmap(xs, ys, max_grid(xs, ys, x, y, p), "W",
                  fmt::format("{} = %{{x}}<br>{} = %{{y}}<br>%{{z:.4g}} W", keys[0], keys[1])));
      plot.layout = {{"xaxis", axis(key_title(keys[0]))},
                     {"yaxis", axis(key_title(keys[1]))},
                     {"height", 520}};
      plots.plots.push_back(plot);
      for (const std::string& key : keys) {
        const auto& k = cols.at(key, csv.name);
        const auto ks = sorted_unique(k);
        Plot curve;
        curve.title =
            fmt::format("Largest mean electrical power at each {} (over the other keys)", key);
        curve.data.push_back(
            trace(ks, max_curve(ks, k, p), "best mean electrical power", "lines+markers"));
        curve.layout = {{"xaxis", axis(key_title(key))},
                        {"yaxis", axis("mean electrical power [W]")},
                        {"height", 360}};
        plots.plots.push_back(curve);
      }
    }
  }
  std::vector<std::string> show = keys;
  for (const char* k : {kPowerKey, "mean_absorbed_power_w", "peak_tension_n", "mean_rpm",
                        "peak_rpm", "energy_balance_residual"}) {
    show.emplace_back(k);
  }
  plots.tables.push_back(rows_table(cols, show, power, "Cases, best mean electrical power first"));
  r.sections.push_back(std::move(plots));
  return r;
}

// ---- matrix and aep ----------------------------------------------------------------------------

// A matrix of `key` per (hs, te) from a list of bin objects, rows Hm0, columns Te.
std::vector<std::vector<double>> bin_grid(const json& bins, const std::vector<double>& hs,
                                          const std::vector<double>& te, const char* key) {
  std::vector<std::vector<double>> z(
      hs.size(), std::vector<double>(te.size(), std::numeric_limits<double>::quiet_NaN()));
  for (const json& b : bins) {
    const auto h = number(b, "hs_m");
    const auto t = number(b, "te_s");
    const auto v = number(b, key);
    if (!h || !t || !v) continue;
    const std::size_t i = index_of(hs, *h);
    const std::size_t k = index_of(te, *t);
    if (i < hs.size() && k < te.size()) z[i][k] = *v;
  }
  return z;
}

Table grid_table(const std::vector<double>& hs, const std::vector<double>& te,
                 const std::vector<std::vector<double>>& z, const std::string& caption) {
  Table t;
  t.caption = caption;
  t.columns.push_back("Hm0 [m] \\ Te [s]");
  for (const double x : te) t.columns.push_back(format_value(x));
  for (std::size_t i = 0; i < hs.size(); ++i) {
    std::vector<std::string> row = {format_value(hs[i])};
    for (const double v : z[i]) row.push_back(std::isfinite(v) ? format_value(v) : "");
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::vector<double> numbers(const json& a) {
  std::vector<double> v;
  if (!a.is_array()) return v;
  for (const json& x : a)
    v.push_back(x.is_number() ? x.get<double>() : std::numeric_limits<double>::quiet_NaN());
  return v;
}

Plot grid_heatmap(const std::vector<double>& hs, const std::vector<double>& te,
                  const std::vector<std::vector<double>>& z, const std::string& title,
                  const std::string& unit) {
  Plot p;
  p.title = title;
  p.data.push_back(heatmap(te, hs, z, unit, "Te = %{x} s<br>Hm0 = %{y} m<br>%{z:.4g} " + unit));
  p.layout = {{"xaxis", axis("energy period Te [s]")},
              {"yaxis", axis("significant wave height Hm0 [m]")},
              {"height", 480}};
  return p;
}

Report matrix_report(const Document& doc) {
  Report r;
  r.kind = "matrix";
  r.title = "wavebuoy matrix: power matrix";
  json bins;
  std::vector<double> hs;
  std::vector<double> te;
  if (doc.is_json) {
    const json& j = doc.json;
    r.config = j.value("config", json());
    bins = j.at("bins");
    hs = numbers(j.value("hs_m", json()));
    te = numbers(j.value("te_s", json()));
    r.subtitle =
        fmt::format("{} | {} seed(s) × {} s per bin | {}", j.value("sea", std::string()),
                    cell_of(j.value("seeds", json())), cell_of(j.value("duration_s", json())),
                    describe_case(r.config, false));
  } else {
    const Columns cols(doc);
    bins = json::array();
    for (std::size_t i = 0; i < cols.rows(); ++i) {
      json b = json::object();
      for (std::size_t c = 0; c < cols.names.size(); ++c)
        b[cols.names[c]] = round6(cols.values[c][i]);
      bins.push_back(b);
    }
    hs = sorted_unique(cols.at("hs_m", doc.name));
    te = sorted_unique(cols.at("te_s", doc.name));
    r.subtitle = fmt::format("{} bins (from the matrix CSV; its --json has the configuration too)",
                             cols.rows());
  }
  std::sort(hs.begin(), hs.end());
  std::sort(te.begin(), te.end());
  Section s;
  s.title = "Power matrix";
  s.paragraphs.push_back(
      "Mean electrical power per sea state (Hm0, Te), averaged over the seeds, and the capture "
      "width ratio P / (J D) (docs/model.md §11).");
  const auto power = bin_grid(bins, hs, te, "mean_power_w");
  s.plots.push_back(grid_heatmap(hs, te, power, "Mean electrical power [W]", "W"));
  const auto cwr = bin_grid(bins, hs, te, "capture_width_ratio");
  s.plots.push_back(grid_heatmap(hs, te, cwr, "Capture width ratio [-]", ""));
  s.tables.push_back(grid_table(hs, te, power, "Mean electrical power [W]"));
  s.tables.push_back(grid_table(hs, te, bin_grid(bins, hs, te, "std_power_w"),
                                "Spread over seeds, standard deviation [W]"));
  s.tables.push_back(grid_table(hs, te, cwr, "Capture width ratio [-]"));
  r.sections.push_back(std::move(s));
  return r;
}

Report aep_report(const Document& doc) {
  const json& j = doc.json;
  Report r;
  r.kind = "aep";
  r.title = "wavebuoy aep: annual energy at a site";
  r.config = j.value("config", json());
  r.subtitle =
      fmt::format("site record {} | Te from {} | {} sea states", j.value("ndbc", std::string()),
                  j.value("period_source", std::string()), cell_of(j.value("sea_states", json())));
  {
    Section s;
    s.title = "Annual energy";
    s.paragraphs.push_back(
        "AEP = 8766 h × Σ P(Hm0, Te) f(Hm0, Te) over the site's scatter table (docs/model.md "
        "§12).");
    s.tables.push_back(metric_table(
        j, {"aep_kwh", "mean_power_w", "capture_width_ratio", "mean_flux_w_per_m", "outside_share"},
        {}, "Site"));
    r.sections.push_back(std::move(s));
  }
  auto hs = numbers(j.value("hs_m", json()));
  auto te = numbers(j.value("te_s", json()));
  const auto count = numbers(j.value("count", json()));
  const auto power = numbers(j.value("bin_power_w", json()));
  if (!hs.empty() && !te.empty() && count.size() == hs.size() * te.size()) {
    const std::size_t nh = hs.size();
    const std::size_t nt = te.size();
    // The share of all the record's sea states: those outside the matrix's bins count as 0 W,
    // so that the bins' energies add up to the AEP.
    double total = 0;
    for (const double c : count) total += std::isfinite(c) ? c : 0.0;
    if (const auto records = number(j, "sea_states"); records && *records >= total)
      total = *records;
    std::vector<std::vector<double>> occurrence(nh, std::vector<double>(nt));
    std::vector<std::vector<double>> p(
        nh, std::vector<double>(nt, std::numeric_limits<double>::quiet_NaN()));
    std::vector<std::vector<double>> energy(
        nh, std::vector<double>(nt, std::numeric_limits<double>::quiet_NaN()));
    for (std::size_t i = 0; i < nh; ++i) {
      for (std::size_t k = 0; k < nt; ++k) {
        const double c = count[i * nt + k];
        occurrence[i][k] = total > 0 ? c / total : 0.0;
        if (power.size() == count.size()) {
          p[i][k] = power[i * nt + k];
          energy[i][k] = 8.766 * p[i][k] * occurrence[i][k];  // kWh per year
        }
      }
    }
    Section s;
    s.title = "Scatter table and energy";
    s.paragraphs.push_back(
        "The site's sea states binned on the power matrix's (Hm0, Te) centres: how often each "
        "occurs (a share of all the record's sea states; those outside the matrix count as 0 W), "
        "the matrix's power there, and what it adds to the year (the bins add up to the AEP).");
    s.plots.push_back(grid_heatmap(hs, te, occurrence, "Occurrence of the sea states [-]", ""));
    if (power.size() == count.size()) {
      s.plots.push_back(grid_heatmap(hs, te, energy, "Annual energy by sea state [kWh]", "kWh"));
      s.tables.push_back(grid_table(hs, te, p, "Mean electrical power of the bins [W]"));
      s.tables.push_back(grid_table(hs, te, energy, "Annual energy by sea state [kWh]"));
    }
    s.tables.push_back(grid_table(hs, te, occurrence, "Occurrence [-]"));
    r.sections.push_back(std::move(s));
  }
  return r;
}

// ---- survival and site loads (docs/model.md §19.5, §19.6) -------------------------------------

const char* const kResponseKeys[] = {"tension_n", "rpm", "torque_nm", "excursion_m", "speed_m_s"};
const char* const kResponseTitles[] = {"chain tension [N]", "shaft speed [RPM]",
                                       "shaft torque [N m]", "buoy excursion |z - z_eq| [m]",
                                       "buoy speed |z'| [m/s]"};

Report survival_report(const Document& doc) {
  const json& j = doc.json;
  Report r;
  r.kind = "survival";
  r.title = fmt::format("wavebuoy survival: long-term extremes ({} method)",
                        j.value("method", std::string()));
  r.config = j.value("config", json());
  r.subtitle = fmt::format(
      "{} years, sea states of {} s | {} seeds x {} s per sea state | {} ({})",
      cell_of(j.value("return_period_years", json())),
      cell_of(j.value("sea_state_duration_s", json())), cell_of(j.value("seeds", json())),
      cell_of(j.value("duration_s", json())), j.value("extreme_method", std::string()),
      j.value("quantile", 0.0) > 0.0 ? fmt::format("quantile {}", j.value("quantile", 0.0))
                                     : std::string("most probable maximum"));
  const json& points = j.at("points");
  const json& design = j.at("design");
  {
    Section s;
    s.title = "Design values";
    s.paragraphs.push_back(
        "Each response's design value and the sea state that gives it (docs/model.md §19.5): "
        "the contour method takes the largest short-term extreme over the sea states sampled "
        "along the environmental contour, the full-sea-state method the level exceeded once in "
        "the return period by the mixture of every occupied bin's short-term distribution.");
    Table t;
    t.caption = "Design values";
    t.columns = {"response", "design value", "Hm0 [m]", "Te [s]"};
    for (std::size_t k = 0; k < 5; ++k) {
      const json& d = design.value(kResponseKeys[k], json::object());
      t.rows.push_back({kResponseTitles[k], cell_of(d.value("value", json())),
                        cell_of(d.value("hm0_m", json())), cell_of(d.value("te_s", json()))});
    }
    s.tables.push_back(std::move(t));
    r.sections.push_back(std::move(s));
  }
  std::vector<double> hm0, te;
  std::array<std::vector<double>, 5> value;
  for (const json& p : points) {
    hm0.push_back(p.value("hm0_m", 0.0));
    te.push_back(p.value("te_s", 0.0));
    for (std::size_t k = 0; k < 5; ++k) {
      value[k].push_back(p.at("responses").at(kResponseKeys[k]).value("value", 0.0));
    }
  }
  Section s;
  s.title = "Sea states";
  s.paragraphs.push_back(
      "The sea states run, coloured by their short-term extreme chain tension (mean over the "
      "seeds), on the site's contour; then each response per sea state.");
  Plot c;
  c.title = "Contour and sea states";
  const json& contour = j.value("contour", json::object());
  const auto ch = numbers(contour.value("hm0_m", json()));
  const auto ct = numbers(contour.value("te_s", json()));
  if (!ch.empty()) c.data.push_back(trace(ct, ch, "contour"));
  json pts = trace(te, hm0, "sea states", "markers");
  pts["marker"] = {{"color", rounded(value[0])},
                   {"colorscale", "Viridis"},
                   {"size", 11},
                   {"colorbar", {{"title", {{"text", "tension [N]"}}}}}};
  c.data.push_back(pts);
  c.layout = {{"xaxis", axis("energy period Te [s]")},
              {"yaxis", axis("significant wave height Hm0 [m]")},
              {"height", 480}};
  s.plots.push_back(std::move(c));
  std::vector<double> index(hm0.size());
  for (std::size_t i = 0; i < index.size(); ++i) index[i] = static_cast<double>(i);
  for (std::size_t k = 0; k < 5; ++k) {
    Plot p;
    p.title = kResponseTitles[k];
    p.data.push_back(trace(index, value[k], kResponseTitles[k], "lines+markers"));
    p.layout = {{"xaxis", axis("sea state")}, {"yaxis", axis(kResponseTitles[k])}, {"height", 320}};
    s.plots.push_back(std::move(p));
  }
  Table t;
  t.caption = "Short-term extremes per sea state (mean over the seeds)";
  t.columns = {"Hm0 [m]", "Te [s]"};
  for (const char* title : kResponseTitles) t.columns.emplace_back(title);
  for (std::size_t i = 0; i < hm0.size() && i < kMaxTableRows; ++i) {
    std::vector<std::string> row = {format_value(hm0[i]), format_value(te[i])};
    for (std::size_t k = 0; k < 5; ++k) row.push_back(format_value(value[k][i]));
    t.rows.push_back(std::move(row));
  }
  s.tables.push_back(std::move(t));
  r.sections.push_back(std::move(s));
  return r;
}

Report site_loads_report(const Document& doc) {
  const json& j = doc.json;
  Report r;
  r.kind = "site-loads";
  r.title = "wavebuoy site-loads: lifetime fatigue of the chain drive";
  r.config = j.value("config", json());
  r.subtitle =
      fmt::format("m = {} | {} years | {} seed(s) x {} s per sea state",
                  cell_of(j.value("m", json())), cell_of(j.value("life_years", json())),
                  cell_of(j.value("seeds", json())), cell_of(j.value("duration_s", json())));
  Section s;
  s.title = "Lifetime DEL and Miner damage";
  s.paragraphs.push_back(
      "1 Hz damage-equivalent loads of the chain tension and the shaft torque per occupied sea "
      "state, the lifetime DEL (Σ f DEL^m)^(1/m) and Miner's damage f_eq T_life DEL^m / K "
      "(docs/model.md §19.6).");
  s.tables.push_back(metric_table(j,
                                  {"lifetime_del_tension_n", "lifetime_del_torque_nm",
                                   "miner_damage_tension", "miner_damage_torque"},
                                  {"bins", "runs", "f_eq_hz"}, "Site"));
  const auto hm0 = numbers(j.value("hm0_m", json()));
  const auto te = numbers(j.value("te_s", json()));
  const auto f = numbers(j.value("frequency", json()));
  const auto dt = numbers(j.value("del_tension_n", json()));
  for (const auto& [values, title] : {std::pair{dt, std::string("DEL of the chain tension [N]")},
                                      std::pair{numbers(j.value("del_torque_nm", json())),
                                                std::string("DEL of the shaft torque [N m]")}}) {
    Plot p;
    p.title = title;
    json pts = trace(te, hm0, title, "markers");
    pts["marker"] = {{"color", rounded(values)},
                     {"colorscale", "Viridis"},
                     {"size", 12},
                     {"colorbar", {{"title", {{"text", title}}}}}};
    p.data.push_back(pts);
    p.layout = {{"xaxis", axis("energy period Te [s]")},
                {"yaxis", axis("significant wave height Hm0 [m]")},
                {"height", 420}};
    s.plots.push_back(std::move(p));
  }
  Table t;
  t.caption = "Per sea state";
  t.columns = {"Hm0 [m]", "Te [s]", "frequency [-]", "DEL tension [N]"};
  for (std::size_t i = 0; i < hm0.size() && i < kMaxTableRows && i < dt.size() && i < f.size();
       ++i) {
    t.rows.push_back(
        {format_value(hm0[i]), format_value(te[i]), format_value(f[i]), format_value(dt[i])});
  }
  s.tables.push_back(std::move(t));
  r.sections.push_back(std::move(s));
  return r;
}

// ---- pareto and optimize -----------------------------------------------------------------------

Report pareto_report(const Document& doc) {
  const json& j = doc.json;
  Report r;
  r.kind = "pareto";
  r.title = "wavebuoy pareto: Pareto front";
  r.config = j.value("config", json());
  const json& objectives = j.at("objectives");
  std::vector<std::string> keys;
  for (const json& o : objectives) {
    keys.push_back(o.is_object() ? o.value("output", std::string()) : o.get<std::string>());
  }
  const json& front = j.at("front");
  r.subtitle =
      fmt::format("{} designs on the front of {} | {} evaluations ({})", front.size(),
                  keys.size() == 2 ? keys[0] + " and " + keys[1] : std::string("the objectives"),
                  cell_of(j.value("evaluations", json())), j.value("method", std::string()));
  Section s;
  s.title = "Front";
  s.paragraphs.push_back(
      "Each point is a design that no other design beats on both objectives; "
      "hover for its parameters.");
  std::vector<std::string> params;
  if (!front.empty() && front[0].contains("design")) {
    for (auto it = front[0]["design"].begin(); it != front[0]["design"].end(); ++it)
      params.push_back(it.key());
  }
  if (keys.size() == 2) {
    std::vector<std::size_t> order(front.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return front[a].value(keys[0], 0.0) < front[b].value(keys[0], 0.0);
    });
    std::vector<double> x;
    std::vector<double> y;
    json text = json::array();
    for (const std::size_t i : order) {
      x.push_back(front[i].value(keys[0], std::numeric_limits<double>::quiet_NaN()));
      y.push_back(front[i].value(keys[1], std::numeric_limits<double>::quiet_NaN()));
      std::string t;
      for (const std::string& p : params)
        t += fmt::format("{} = {}<br>", p, cell_of(front[i]["design"][p]));
      text.push_back(t);
    }
    Plot p;
    p.title = fmt::format("{} against {}", label_of(keys[1]).text, label_of(keys[0]).text);
    json tr = trace(x, y, "front", "lines+markers");
    tr["text"] = text;
    tr["hovertemplate"] = "%{text}%{x:.4g}, %{y:.4g}<extra></extra>";
    p.data.push_back(tr);
    p.layout = {{"xaxis", axis(axis_title(keys[0]))},
                {"yaxis", axis(axis_title(keys[1]))},
                {"height", 480}};
    s.plots.push_back(p);
  }
  Table t;
  t.caption = "The designs of the front";
  for (const std::string& p : params) t.columns.push_back(key_title(p));
  for (const std::string& k : keys) t.columns.push_back(axis_title(k));
  for (const json& d : front) {
    std::vector<std::string> row;
    for (const std::string& p : params) row.push_back(cell_of(d["design"].value(p, json())));
    for (const std::string& k : keys) row.push_back(cell_of(d.value(k, json())));
    t.rows.push_back(std::move(row));
  }
  s.tables.push_back(t);
  r.sections.push_back(std::move(s));
  return r;
}

Report optimize_report(const Document& doc, const Document* history) {
  const json& j = doc.json;
  Report r;
  r.kind = "optimize";
  r.title = "wavebuoy optimize";
  const json& summary = j.value("summary", json::object());
  r.config = summary.value("config", json());
  const json& objective = j.value("objective", json::object());
  const std::string output = objective.value("output", std::string(kPowerKey));
  r.subtitle =
      fmt::format("{} {} by {} | {} evaluations | {}",
                  objective.value("maximize", true) ? "maximise" : "minimise", output,
                  j.value("method", std::string()), cell_of(j.value("evaluations", json())),
                  j.value("feasible", true) ? "best design feasible" : "NO feasible design");
  {
    Section s;
    s.title = "Best design";
    Table t;
    t.caption = "Best design";
    t.columns = {"key", "value"};
    const json best = j.value("best", json::object());
    for (auto it = best.begin(); it != best.end(); ++it) {
      t.rows.push_back({key_title(it.key()), cell_of(it.value())});
    }
    t.rows.push_back({"objective: " + output, cell_of(objective.value("value", json()))});
    s.tables.push_back(t);
    if (j.contains("stages") && j["stages"].is_array()) {
      Table st;
      st.caption = "Stages";
      st.columns = {"stage", "evaluations", "best objective"};
      for (const json& g : j["stages"]) {
        st.rows.push_back({g.value("name", std::string()), cell_of(g.value("evaluations", json())),
                           cell_of(g.value("best_objective", json()))});
      }
      s.tables.push_back(st);
    }
    s.tables.push_back(metric_table(summary, {kPowerKey, "peak_tension_n", "mean_rpm", "peak_rpm"},
                                    {}, "The best design's summary"));
    r.sections.push_back(std::move(s));
  }
  if (history != nullptr) {
    const Columns cols(*history);
    const auto& e = cols.at("evaluation", history->name);
    const auto& o = cols.at("objective", history->name);
    std::vector<double> best(o.size());
    const bool maximize = objective.value("maximize", true);
    double b = std::numeric_limits<double>::quiet_NaN();
    const auto feasible = cols.find("feasible");
    for (std::size_t i = 0; i < o.size(); ++i) {
      const bool ok = !feasible || cols.values[*feasible][i] != 0.0;
      if (ok && std::isfinite(o[i]) && (!std::isfinite(b) || (maximize ? o[i] > b : o[i] < b)))
        b = o[i];
      best[i] = b;
    }
    Section s;
    s.title = "Convergence";
    Plot p;
    p.title = "Objective of each evaluated design, and the best so far";
    p.data.push_back(trace(e, o, "evaluated", "markers"));
    p.data.push_back(trace(e, best, "best so far", "lines"));
    p.layout = {
        {"xaxis", axis("evaluation")}, {"yaxis", axis(axis_title(output))}, {"height", 420}};
    s.plots.push_back(p);
    r.sections.push_back(std::move(s));
  }
  return r;
}

// ---- study paper -------------------------------------------------------------------------------

Report study_paper_report(const Document& study, const std::vector<Document>& csvs) {
  const json& j = study.json;
  Report r;
  r.kind = "study-paper";
  r.title = "wavebuoy study paper: the paper's System Optimization";
  r.config = j.value("base_config", json());
  r.subtitle = fmt::format("Table 1 as given: {} W | at the paper's joint optimum: {} W",
                           cell_of(j.value("base_power_w", json())),
                           cell_of(j.value("power_at_paper_joint_w", json())));
  auto find_csv = [&](const std::string& name) -> const Document* {
    for (const Document& d : csvs) {
      const std::string& n = d.name;
      if (n.size() >= name.size() && n.compare(n.size() - name.size(), name.size(), name) == 0)
        return &d;
    }
    return nullptr;
  };
  Section table;
  table.title = "The paper's optima and wavebuoy's";
  Table t;
  t.caption = "One-dimensional studies (docs/model.md §8)";
  t.columns = {"study", "paper's optimum", "wavebuoy's optimum", "power at wavebuoy's optimum [W]",
               "power at the paper's optimum [W]"};
  Section curves;
  curves.title = "Power curves";
  curves.paragraphs.push_back(
      "Mean electrical power of each one-dimensional study, with the "
      "paper's optimum and wavebuoy's marked.");
  for (const json& c : j.value("curves", json::array())) {
    const std::string key = c.value("key", std::string());
    t.rows.push_back({c.value("spec", key), cell_of(c.value("paper_optimum", json())),
                      cell_of(c.value("best", json())), cell_of(c.value("best_power_w", json())),
                      cell_of(c.value("power_at_paper_optimum_w", json()))});
    const Document* d = find_csv(c.value("csv", std::string()));
    if (d == nullptr) continue;
    const Columns cols(*d);
    Plot p;
    p.title = fmt::format("Mean electrical power against {}", key);
    p.data.push_back(
        trace(cols.at(key, d->name), cols.at(kPowerKey, d->name), "wavebuoy", "lines"));
    const auto mark = [&](const char* x, const char* y, const std::string& name,
                          const char* colour) {
      const auto vx = number(c, x);
      const auto vy = number(c, y);
      if (!vx || !vy) return;
      json tr = trace({*vx}, {*vy}, name, "markers");
      tr["marker"] = {{"size", 11}, {"color", colour}, {"symbol", "diamond"}};
      p.data.push_back(tr);
    };
    mark("best", "best_power_w", "wavebuoy's optimum", "#0b5fa5");
    mark("paper_optimum", "power_at_paper_optimum_w", "the paper's optimum", "#c0504d");
    p.layout = {{"xaxis", axis(key_title(key))},
                {"yaxis", axis("mean electrical power [W]")},
                {"height", 400}};
    curves.plots.push_back(p);
  }
  if (j.contains("nlopt") && j["nlopt"].is_object()) {
    const json& n = j["nlopt"];
    std::string best;
    for (const json& x : n.value("best", json::array()))
      best += (best.empty() ? "" : ", ") + cell_of(x);
    std::string paper;
    for (const json& x : j.value("paper_joint", json::array()))
      paper += (paper.empty() ? "" : ", ") + cell_of(x);
    t.rows.push_back(
        {fmt::format("NLopt joint (I, GR, L), {} runs", cell_of(n.value("evaluations", json()))),
         paper, best, cell_of(n.value("best_power_w", json())),
         cell_of(j.value("power_at_paper_joint_w", json()))});
  }
  table.tables.push_back(t);
  r.sections.push_back(std::move(table));
  r.sections.push_back(std::move(curves));
  if (const Document* d = find_csv("joint_grid.csv")) {
    const Columns cols(*d);
    const auto& x = cols.at("pto.inertia", d->name);
    const auto& y = cols.at("pto.gear_ratio", d->name);
    const auto xs = sorted_unique(x);
    const auto ys = sorted_unique(y);
    Section s;
    s.title = "Joint grid";
    s.paragraphs.push_back(fmt::format(
        "The joint grid of {} runs over inertia, gear ratio and threshold: the largest mean "
        "electrical power over the threshold for each (I, GR).",
        cols.rows()));
    Plot p;
    p.title = "Largest mean electrical power over L, by inertia and gear ratio [W]";
    p.data.push_back(heatmap(xs, ys, max_grid(xs, ys, x, y, cols.at(kPowerKey, d->name)), "W",
                             "I = %{x} kg m²<br>GR = %{y}<br>%{z:.4g} W"));
    p.layout = {{"xaxis", axis(key_title("pto.inertia"))},
                {"yaxis", axis(key_title("pto.gear_ratio"))},
                {"height", 520}};
    s.plots.push_back(p);
    std::vector<std::string> show = {"pto.inertia", "pto.gear_ratio", "control.threshold_rpm",
                                     kPowerKey, "peak_tension_n"};
    Table best = rows_table(cols, show, cols.find(kPowerKey), "Best designs of the joint grid");
    if (best.rows.size() > 20) best.rows.resize(20);
    best.caption = fmt::format("The 20 best of the joint grid's {} designs", cols.rows());
    s.tables.push_back(best);
    r.sections.push_back(std::move(s));
  }
  return r;
}

// ---- study controls ----------------------------------------------------------------------------

Report study_controls_report(const Document& study, const std::vector<Document>& csvs) {
  const json& j = study.json;
  Report r;
  r.kind = "study-controls";
  r.title = "wavebuoy study controls: WEC-Sim's Controls suite on the OES Task 10 sphere";
  r.config = j.value("base_config", json());
  r.subtitle = describe_case(r.config, false);
  if (j.value("quick", false)) r.subtitle += " | quick mode: fewer points, shorter runs";
  auto find_csv = [&](const std::string& name) -> const Document* {
    for (const Document& d : csvs) {
      const std::string& n = d.name;
      if (d.is_json || n.size() < name.size()) continue;
      if (n.compare(n.size() - name.size(), name.size(), name) == 0 &&
          (n.size() == name.size() || n[n.size() - name.size() - 1] == '/'))
        return &d;
    }
    return nullptr;
  };
  Section table;
  table.title = "The best setting of each case";
  Table t;
  t.caption =
      "Per case: the best setting by mean electrical power (averaged over the seeds in "
      "the irregular sea), its powers and peaks";
  t.columns = {"case",
               "sea",
               "window",
               "runs",
               "best setting",
               "mean electrical power [W]",
               "mean mechanical power [W]",
               "returned to the sea [W]",
               "peak PTO force [N]",
               "peak force rate [N/s]",
               "peak |z| [m]",
               "peak |ż| [m/s]",
               "latched",
               "declutched",
               "constraint violation"};
  Section curves;
  curves.title = "Cases";
  curves.paragraphs.push_back(
      "Mean electrical power of each case against its setting (the reactive grid as a heat "
      "map); in the irregular sea, one value per seed.");
  Plot irregular;
  irregular.title = "The irregular sea: mean electrical power per seed";
  for (const json& c : j.value("cases", json::array())) {
    const std::string name = c.value("name", std::string());
    t.rows.push_back({name, c.value("sea", std::string()), c.value("window", std::string()),
                      cell_of(c.value("runs", json())), c.value("best_setting", std::string()),
                      cell_of(c.value(kPowerKey, json())),
                      cell_of(c.value("mean_mechanical_power_w", json())),
                      cell_of(c.value("mean_pto_returned_power_w", json())),
                      cell_of(c.value("peak_pto_force_n", json())),
                      cell_of(c.value("peak_pto_force_rate_n_per_s", json())),
                      cell_of(c.value("peak_excursion_m", json())),
                      cell_of(c.value("peak_speed_m_per_s", json())),
                      cell_of(c.value("latched_fraction", json())),
                      cell_of(c.value("declutched_fraction", json())),
                      cell_of(c.value("constraint_violation", json()))});
    const Document* d = find_csv(c.value("csv", std::string()));
    if (d == nullptr) continue;
    const Columns cols(*d);
    std::vector<std::string> keys;
    for (const json& a : c.value("axes", json::array())) keys.push_back(a.value("key", ""));
    if (keys.empty()) continue;
    const auto& p = cols.at(kPowerKey, d->name);
    if (keys.back() == "wave.seed") {
      // The irregular sea: each seed's power, one trace per case (per Kp for the passive sweep,
      // its best Kp only).
      const auto& seed = cols.at("wave.seed", d->name);
      std::vector<double> x, y;
      const json best = c.value("best", json::object());
      for (std::size_t i = 0; i < cols.rows(); ++i) {
        bool keep = true;
        for (const std::string& k : keys) {
          if (k == "wave.seed") continue;
          const auto v = number(best, k.c_str());
          if (v && cols.at(k, d->name)[i] != *v) keep = false;
        }
        if (!keep) continue;
        x.push_back(seed[i]);
        y.push_back(p[i]);
      }
      json tr = trace(x, y, fmt::format("{} ({})", name, c.value("best_setting", "")), "markers");
      tr["marker"] = {{"size", 10}};
      irregular.data.push_back(tr);
      continue;
    }
    Plot plot;
    plot.title = c.value("title", name);
    if (keys.size() == 2) {
      const auto& x = cols.at(keys[0], d->name);
      const auto& y = cols.at(keys[1], d->name);
      const auto xs = sorted_unique(x);
      const auto ys = sorted_unique(y);
      plot.data.push_back(
          heatmap(xs, ys, max_grid(xs, ys, x, y, p), "W",
                  fmt::format("{} = %{{x}}<br>{} = %{{y}}<br>%{{z:.4g}} W", keys[0], keys[1])));
      plot.layout = {{"xaxis", axis(key_title(keys[0]))},
                     {"yaxis", axis(key_title(keys[1]))},
                     {"height", 480}};
    } else {
      const auto& x = cols.at(keys[0], d->name);
      plot.data.push_back(trace(x, p, "mean electrical power", "lines+markers"));
      if (const auto f = cols.find("peak_pto_force_n")) {
        json tr = trace(x, cols.values[*f], "peak PTO force", "lines+markers");
        tr["yaxis"] = "y2";
        tr["line"] = {{"dash", "dot"}};
        plot.data.push_back(tr);
      }
      json y2 = axis("peak PTO force [N]");
      y2["overlaying"] = "y";
      y2["side"] = "right";
      plot.layout = {{"xaxis", axis(key_title(keys[0]))},
                     {"yaxis", axis("mean electrical power [W]")},
                     {"yaxis2", y2},
                     {"legend", {{"orientation", "h"}, {"y", -0.2}}},
                     {"height", 400}};
    }
    curves.plots.push_back(plot);
  }
  table.tables.push_back(t);
  r.sections.push_back(std::move(table));
  if (!irregular.data.empty()) {
    irregular.layout = {{"xaxis", axis("wave.seed")},
                        {"yaxis", axis("mean electrical power [W]")},
                        {"height", 400}};
    curves.plots.push_back(irregular);
  }
  r.sections.push_back(std::move(curves));
  return r;
}

bool is_timeseries(const Document& d) {
  return !d.is_json && d.rows.front().size() >= 2 && d.rows.front()[0] == "t" &&
         d.rows.front()[1] == "eta";
}

std::string kinds_found(const std::vector<Document>& docs) {
  std::string s;
  for (const Document& d : docs) {
    s += (s.empty() ? "" : ", ") + fmt::format("{} ({})", d.name, d.is_json ? "JSON" : "CSV");
  }
  return s;
}

}  // namespace

Report build_report(const std::vector<Document>& docs) {
  if (docs.empty()) throw report_error("report", "no input documents");
  const Document* summary = nullptr;
  const Document* series = nullptr;
  const Document* manifest = nullptr;
  const Document* matrix = nullptr;
  const Document* aep = nullptr;
  const Document* pareto = nullptr;
  const Document* optimize = nullptr;
  const Document* study = nullptr;
  const Document* controls = nullptr;
  const Document* survival = nullptr;
  const Document* site_loads = nullptr;
  std::vector<const Document*> tables;
  for (const Document& d : docs) {
    if (d.is_json) {
      const json& j = d.json;
      if (!j.is_object()) throw report_error(d.name, "a JSON document that is not an object");
      if (j.value("study", std::string()) == "controls" && j.contains("cases")) {
        controls = &d;
      } else if (j.contains("design") && j.contains("points") &&
                 j.contains("return_period_years")) {
        survival = &d;
      } else if (j.contains("lifetime_del_tension_n")) {
        site_loads = &d;
      } else if (j.contains("curves") && j.contains("paper_joint")) {
        study = &d;
      } else if (j.contains("grid") && j.contains("columns")) {
        manifest = &d;
      } else if (j.contains("aep_kwh")) {
        aep = &d;
      } else if (j.contains("bins") && j.contains("hs_m") && j.contains("te_s")) {
        matrix = &d;
      } else if (j.contains("front") && j.contains("objectives")) {
        pareto = &d;
      } else if (j.contains("best") && j.contains("objective") && j.contains("summary")) {
        optimize = &d;
      } else if (j.contains(kPowerKey) && j.contains("config")) {
        summary = &d;
      } else {
        throw report_error(d.name,
                           "a JSON document that is not the output of a wavebuoy "
                           "command that reports (simulate --json, a sweep's manifest, "
                           "matrix/aep/pareto/optimize/survival/site-loads --json, a study's "
                           "study.json)");
      }
    } else if (is_timeseries(d)) {
      series = &d;
    } else if (d.rows.front().size() >= 3 && d.rows.front()[0] == "hs_m" &&
               d.rows.front()[1] == "te_s") {
      matrix = &d;
    } else {
      tables.push_back(&d);
    }
  }
  Report r;
  if (controls != nullptr) {
    r = study_controls_report(*controls, docs);
  } else if (survival != nullptr) {
    r = survival_report(*survival);
  } else if (site_loads != nullptr) {
    r = site_loads_report(*site_loads);
  } else if (study != nullptr) {
    r = study_paper_report(*study, docs);
  } else if (manifest != nullptr) {
    if (tables.size() != 1) {
      throw report_error(manifest->name,
                         fmt::format("a sweep report needs the sweep's CSV with its "
                                     "manifest; found {}",
                                     kinds_found(docs)));
    }
    r = sweep_report(*manifest, *tables.front());
  } else if (aep != nullptr) {
    r = aep_report(*aep);
  } else if (matrix != nullptr) {
    r = matrix_report(*matrix);
  } else if (pareto != nullptr) {
    r = pareto_report(*pareto);
  } else if (optimize != nullptr) {
    const Document* history = tables.empty() ? nullptr : tables.front();
    r = optimize_report(*optimize, history);
  } else if (summary != nullptr) {
    r = simulate_report(*summary, series);
  } else {
    throw report_error(docs.front().name,
                       fmt::format("cannot tell which run or study these documents are from: {} "
                                   "(a time series needs its summary: simulate --json)",
                                   kinds_found(docs)));
  }
  for (const Document& d : docs) r.sources.push_back(d.name);
  return r;
}

}  // namespace wavebuoy::report
