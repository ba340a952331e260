// wavebuoy._core: the pybind11 bindings of the wavebuoy library. A thin layer: every run goes
// through the same C++ functions as the command-line program (ConfigBuilder, simulate, run_bench,
// run_sweep, calibrate, summary_to_json ...); results are handed to Python as plain dicts (from
// the library's JSON converters) and NumPy arrays. The GIL is released while the model runs.
// The user-facing API (keyword overrides, result classes, plots) is python/wavebuoy/__init__.py.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <future>
#include <optional>
#include <string>
#include <system_error>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/config/layers.hpp"
#include "wavebuoy/errors.hpp"
#include "wavebuoy/io/files.hpp"
#include "wavebuoy/io/io.hpp"
#include "wavebuoy/report/report.hpp"
#include "wavebuoy/run/bench.hpp"
#include "wavebuoy/run/hull_report.hpp"
#include "wavebuoy/run/simulate.hpp"
#include "wavebuoy/study/calibrate.hpp"
#include "wavebuoy/study/controls.hpp"
#include "wavebuoy/study/engine.hpp"
#include "wavebuoy/study/matrix.hpp"
#include "wavebuoy/study/optimize.hpp"
#include "wavebuoy/study/site.hpp"
#include "wavebuoy/study/survival.hpp"
#include "wavebuoy/study/sweep.hpp"
#include "wavebuoy/version.hpp"

namespace py = pybind11;

namespace wavebuoy::python {

namespace {

// ---- nlohmann::json <-> Python ----

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const auto& v : j) out.append(to_python(v));
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (const auto& [k, v] : j.items()) out[py::str(k)] = to_python(v);
      return out;
    }
    default:
      return py::none();
  }
}

// A Python value (dict, list, tuple, bool, int, float, str, None, NumPy scalar) as JSON, for
// ConfigBuilder::load_json. Anything else is a TypeError.
nlohmann::json to_json(py::handle h) {
  if (h.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(h)) return h.cast<bool>();
  if (py::isinstance<py::int_>(h)) {
    // An int beyond 64 bits (10**400) is a number like any other for the configuration, whose
    // range checks then refuse it as a ConfigError (it was a pybind11 cast error): the nearest
    // double, infinite beyond the doubles' range.
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(h.ptr(), &overflow);
    if (overflow == 0) return static_cast<std::int64_t>(v);
    const double d = PyLong_AsDouble(h.ptr());
    if (d == -1.0 && PyErr_Occurred() != nullptr) {
      PyErr_Clear();
      return overflow > 0 ? HUGE_VAL : -HUGE_VAL;
    }
    return d;
  }
  if (py::isinstance<py::float_>(h)) return h.cast<double>();
  if (py::isinstance<py::str>(h)) return h.cast<std::string>();
  if (py::isinstance<py::dict>(h)) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [k, v] : h.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k)) {
        throw py::type_error("configuration keys must be str, not " +
                             py::str(py::type::handle_of(k).attr("__name__")).cast<std::string>());
      }
      out[k.cast<std::string>()] = to_json(v);
    }
    return out;
  }
  if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& v : h) out.push_back(to_json(v));
    return out;
  }
  if (py::hasattr(h, "item") && py::hasattr(h, "dtype")) return to_json(h.attr("item")());
  throw py::type_error("cannot use a value of type " +
                       py::str(py::type::handle_of(h).attr("__name__")).cast<std::string>() +
                       " in a configuration");
}

// ---- reports (docs/guide/report.md) ----

// A CSV document from columns of Python sequences (numbers, or str for names such as the mode),
// numbers with 9 significant digits as the program writes its time series (io.cpp).
report::Document table_document(const py::tuple& t) {
  if (t.size() != 3)
    throw py::value_error("a table item is (name, [column names], {name: column})");
  report::Document doc;
  doc.name = t[0].cast<std::string>();
  const auto names = t[1].cast<std::vector<std::string>>();
  const py::dict columns = t[2].cast<py::dict>();
  std::vector<py::sequence> cols;
  std::size_t rows = 0;
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (!columns.contains(names[c])) throw py::key_error("no column '" + names[c] + "'");
    py::object col = columns[py::str(names[c])];
    if (py::hasattr(col, "tolist")) col = col.attr("tolist")();
    cols.push_back(col.cast<py::sequence>());
    if (c == 0) rows = py::len(cols.back());
    if (py::len(cols.back()) != rows) {
      throw py::value_error("column '" + names[c] + "' has another length than '" + names[0] + "'");
    }
  }
  doc.rows.push_back(names);
  for (std::size_t r = 0; r < rows; ++r) {
    std::vector<std::string> row;
    row.reserve(cols.size());
    for (const py::sequence& col : cols) {
      const py::handle v = col[r];
      row.push_back(py::isinstance<py::str>(v) ? v.cast<std::string>()
                                               : fmt::format("{:.9g}", v.cast<double>()));
    }
    doc.rows.push_back(std::move(row));
  }
  return doc;
}

std::string write_report_py(const std::string& out, const py::list& items,
                            const std::string& title) {
  std::vector<report::Document> docs;
  for (const py::handle item : items) {
    if (py::isinstance<py::str>(item)) {
      for (report::Document& d : report::read_documents(item.cast<std::string>())) {
        docs.push_back(std::move(d));
      }
    } else if (py::isinstance<py::dict>(item)) {
      docs.push_back(report::Document{"python", true, to_json(item), {}});
    } else if (py::isinstance<py::tuple>(item)) {
      docs.push_back(table_document(item.cast<py::tuple>()));
    } else {
      throw py::type_error("a report item is a path, a dict or a (name, names, columns) tuple");
    }
  }
  check_output_file(out);
  return report::write_report(out, docs, title);
}

// ---- configuration layers ----

// The library's layering (layered_builder) of the package's arguments: `base` as (assignment,
// label) pairs; `config` None or (form "file" | "toml" | "dict", value, origin); `overrides` as
// (key, value, label) with Python values, or an exception instance to be raised in its turn. A
// value that cannot be used is raised in its turn too, after the errors of the layers before it.
ConfigBuilder layered_builder_py(const std::vector<std::pair<std::string, std::string>>& base,
                                 const py::object& config, const py::list& overrides) {
  ConfigLayers layers;
  for (const auto& [assignment, label] : base) {
    layers.base.push_back(ConfigSetting::assignment(assignment, label));
  }
  if (!config.is_none()) {
    const auto [form, value, origin] =
        config.cast<std::tuple<std::string, py::object, std::string>>();
    if (form == "file") {
      layers.config = ConfigSource::file(value.cast<std::string>());
    } else if (form == "toml") {
      layers.config = ConfigSource::toml(value.cast<std::string>(), origin);
    } else {
      layers.config = ConfigSource::json(to_json(value), origin);
    }
  }
  for (const py::handle item : overrides) {
    if (PyExceptionInstance_Check(item.ptr()) != 0) {
      PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(item.ptr())), item.ptr());
      layers.overrides.push_back(
          ConfigSetting::failed(std::make_exception_ptr(py::error_already_set())));
      continue;
    }
    const auto entry = item.cast<py::tuple>();
    try {
      if (!py::isinstance<py::str>(entry[0])) {
        throw py::type_error(
            "configuration keys must be str, not " +
            py::str(py::type::handle_of(entry[0]).attr("__name__")).cast<std::string>());
      }
      layers.overrides.push_back(ConfigSetting::json_value(
          entry[0].cast<std::string>(), to_json(entry[1]), entry[2].cast<std::string>()));
    } catch (...) {
      layers.overrides.push_back(ConfigSetting::failed(std::current_exception()));
    }
  }
  return layered_builder(layers);
}

// ---- results ----

template <typename T>
py::array_t<T> to_array(std::vector<T>&& v) {
  auto* owned = new std::vector<T>(std::move(v));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(static_cast<py::ssize_t>(owned->size()), owned->data(), owner);
}

// A time series with the mode also as fixed-width UCS-4 text (NumPy dtype <U7), prepared while
// the GIL is released so that handing it to Python is a copy-free wrap.
struct Series {
  TimeSeries s;
  std::vector<char32_t> mode_text;
};
constexpr std::size_t mode_width = 7;  // "coupled", "sliding"

Series with_mode_text(TimeSeries&& s) {
  Series out{std::move(s), {}};
  out.mode_text.assign(out.s.mode.size() * mode_width, U'\0');
  for (std::size_t i = 0; i < out.s.mode.size(); ++i) {
    const char* name = mode_name(out.s.mode[i]);
    for (std::size_t k = 0; k < mode_width && name[k] != '\0'; ++k) {
      out.mode_text[i * mode_width + k] = static_cast<char32_t>(name[k]);
    }
  }
  return out;
}

py::dict series_to_python(Series&& series) {
  TimeSeries& s = series.s;
  const auto n = static_cast<py::ssize_t>(s.mode.size());
  auto* text = new std::vector<char32_t>(std::move(series.mode_text));
  py::capsule text_owner(text, [](void* p) { delete static_cast<std::vector<char32_t>*>(p); });
  py::array mode_names(py::dtype("<U7"), {n},
                       {static_cast<py::ssize_t>(mode_width * sizeof(char32_t))}, text->data(),
                       text_owner);
  std::vector<std::uint8_t> mode(s.mode.size());
  for (std::size_t i = 0; i < s.mode.size(); ++i) mode[i] = static_cast<std::uint8_t>(s.mode[i]);
  py::dict d;
  d["mode"] = mode_names;
  d["t"] = to_array(std::move(s.t));
  d["eta"] = to_array(std::move(s.eta));
  d["z"] = to_array(std::move(s.z));
  d["zdot"] = to_array(std::move(s.zdot));
  d["omega"] = to_array(std::move(s.omega));
  d["rpm"] = to_array(std::move(s.rpm));
  d["tension"] = to_array(std::move(s.tension));
  d["power"] = to_array(std::move(s.power));
  d["load"] = to_array(std::move(s.load));
  d["mode_code"] = to_array(std::move(mode));
  return d;
}

// (summary dict, time-series dict or None)
py::tuple run_result(const nlohmann::json& summary, Series&& series, bool timeseries) {
  py::object out = py::none();
  if (timeseries) out = series_to_python(std::move(series));
  return py::make_tuple(to_python(summary), out);
}

// docs/model.md §17.3: a Python callable controller(m) -> PTO force [N], called every control.dt
// with a wavebuoy._core.Measurement (the GIL taken for the call; an exception it raises ends the
// run and reaches the caller).
class PyController final : public control::Controller {
 public:
  explicit PyController(py::object fn) : fn_(std::move(fn)) {}
  double pto_force(const control::Measurement& m) override {
    py::gil_scoped_acquire acquire;
    return fn_(m).cast<double>();
  }

 private:
  py::object fn_;
};

py::tuple simulate_py(const Config& config, bool timeseries, const py::object& controller) {
  RunOptions options;
  options.record_timeseries = timeseries;
  std::optional<PyController> user;
  if (!controller.is_none()) {
    if (!PyCallable_Check(controller.ptr())) {
      throw py::type_error("controller must be a callable: controller(measurement) -> force [N]");
    }
    user.emplace(controller);
    options.controller = &*user;
  }
  Series series;
  nlohmann::json summary;
  {
    py::gil_scoped_release release;
    Result result = simulate(config, options);
    summary = summary_to_json(result.summary, config);
    if (timeseries) series = with_mode_text(std::move(result.series));
  }
  return run_result(summary, std::move(series), timeseries);
}

// As `wavebuoy hull`: the hull's report (the --json dict) and, for each format given a path, its
// wetted-surface mesh written there (all made before any is written).
py::object hull_py(const Config& config, const std::optional<double>& draft, std::size_t panels,
                   const std::optional<std::string>& stl, const std::optional<std::string>& gdf,
                   const std::optional<std::string>& nemoh, bool stl_ascii) {
  nlohmann::json j;
  {
    py::gil_scoped_release release;
    const HullReport r = hull_report(config, draft);
    j = hull_report_json(r);
    if (stl || gdf || nemoh) {
      const mesh::PanelMesh m = hull_mesh(config, r, panels);
      const mesh::MeshCheck k = mesh::check_mesh(m);
      const std::string title = "wavebuoy hull: buoy.shape = " + r.shape;
      std::string s_stl, s_gdf, s_nemoh;
      if (stl) s_stl = stl_ascii ? mesh::to_stl_ascii(m, title) : mesh::to_stl_binary(m, title);
      if (gdf) s_gdf = mesh::to_gdf(m, title, r.g);
      if (nemoh) s_nemoh = mesh::to_nemoh(m);
      if (stl) write_file_atomic(*stl, s_stl);
      if (gdf) write_file_atomic(*gdf, s_gdf);
      if (nemoh) write_file_atomic(*nemoh, s_nemoh);
      j["mesh"] = {{"panels", k.panels},
                   {"triangles", k.triangles},
                   {"circumferential", m.circumferential},
                   {"volume_m3", k.volume},
                   {"waterplane_m2", k.waterplane},
                   {"z_buoyancy_m", k.z_buoyancy},
                   {"boundary_edges_off_waterline", k.boundary_edges_off_waterline},
                   {"nonmanifold_edges", k.nonmanifold_edges},
                   {"misoriented_edges", k.misoriented_edges}};
    }
  }
  return to_python(j);
}

// As `wavebuoy bench`: build, check sim.dt against the platform period where sim.dt (or else
// bench.frequency) was set, run, and the JSON summary with bench.tension_input.
py::tuple bench_py(const ConfigBuilder& builder, bool timeseries,
                   const std::optional<std::string>& tension_input) {
  const Config config = build_bench_config(builder);
  Series series;
  nlohmann::json summary;
  {
    py::gil_scoped_release release;
    TensionRecord record;
    BenchOptions options;
    options.record_timeseries = timeseries;
    if (tension_input) {
      record = read_tension_csv(*tension_input);
      options.tension_input = &record;
    }
    Result result = run_bench(config, options);
    summary = bench_summary_to_json(result.summary, config);
    summary["bench"]["tension_input"] =
        tension_input ? nlohmann::json(*tension_input) : nlohmann::json(nullptr);
    if (timeseries) series = with_mode_text(std::move(result.series));
  }
  return run_result(summary, std::move(series), timeseries);
}

// ---- sweeps ----

// A study's progress callback (GIL released): checks Python's signals at most every 50 ms, so
// that other Python threads holding the GIL do not slow the study down; false (stop) once one
// is pending, and `signalled` says so (raise it with py::error_already_set).
struct SignalPoll {
  bool signalled = false;
  std::chrono::steady_clock::time_point last_check = std::chrono::steady_clock::now();
  bool operator()() {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_check < std::chrono::milliseconds(50)) return true;
    last_check = now;
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() != 0) {
      signalled = true;
      return false;
    }
    return true;
  }
};

// A scratch folder removed with everything in it when the sweep is done.
struct ScratchDir {
  std::filesystem::path path;
  ScratchDir() {
    static std::atomic<unsigned> counter{0};
    path = std::filesystem::temp_directory_path() /
           fmt::format("wavebuoy-py-sweep-{}-{}", static_cast<long>(::getpid()), counter++);
    std::filesystem::create_directories(path);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

// A sweep's table as columns: {name: float64 array}, the whole-number outputs (steps,
// rhs_evaluations) as int64.
py::dict sweep_columns(const SweepTable& table, std::vector<std::string>& names) {
  names = table.keys;
  names.insert(names.end(), table.columns.begin(), table.columns.end());
  py::dict out;
  for (std::size_t k = 0; k < table.keys.size(); ++k) {
    out[py::str(table.keys[k])] = to_array(table.column(table.keys[k]));
  }
  for (const auto& o : summary_outputs()) {
    std::vector<double> v = table.column(o.name);
    if (o.integer) {
      out[py::str(o.name)] = to_array(std::vector<std::int64_t>(v.begin(), v.end()));
    } else {
      out[py::str(o.name)] = to_array(std::move(v));
    }
  }
  return out;
}

// run_sweep (with its files in `out`, if given), the table as columns. Ctrl-C stops the sweep
// between cases (KeyboardInterrupt; with `out` the journal is kept for resume=True).
py::dict sweep_py(const Config& base, const std::vector<std::string>& vary, unsigned threads,
                  const std::optional<std::string>& out, bool resume) {
  Grid grid;
  for (const auto& spec : vary) grid.axes.push_back(parse_axis(spec));
  SweepOptions options;
  options.threads = threads;
  options.resume = resume;
  if (out) options.out = *out;
  SignalPoll poll;
  options.progress = [&poll](std::size_t, std::size_t, std::size_t) { return poll(); };
  SweepReport report;
  {
    py::gil_scoped_release release;
    report = run_sweep(base, grid, options);
  }
  if (poll.signalled) throw py::error_already_set();
  std::vector<std::string> names;
  py::dict columns = sweep_columns(report.table, names);
  py::list keys;
  for (const auto& a : grid.axes) keys.append(a.key);
  py::dict d;
  d["keys"] = keys;
  d["names"] = names;
  d["columns"] = columns;
  d["cases"] = report.cases;
  d["computed"] = report.computed;
  d["wall_s"] = report.wall_s;
  d["already_complete"] = report.already_complete;
  d["manifest"] = to_python(report.manifest);
  d["out"] = out ? py::object(py::str(*out)) : py::object(py::none());
  return d;
}

// ---- study controls ----

// run_controls_study into `out_dir` (the CSVs, table.md, study.json; the built-in sphere.out
// when `builtin_bem`), as `wavebuoy study controls` without its figures. Ctrl-C stops between
// cases (KeyboardInterrupt; the sweeps' journals are kept and a rerun resumes).
py::dict study_controls_py(const Config& base, const std::string& out_dir, bool builtin_bem,
                           unsigned threads, bool quick) {
  ControlsStudyOptions options;
  options.out_dir = out_dir;
  options.threads = threads;
  options.quick = quick;
  SignalPoll poll;
  options.progress = [&poll](const std::string&, std::size_t, std::size_t) { return poll(); };
  nlohmann::json j;
  std::string table;
  {
    py::gil_scoped_release release;
    try {
      if (builtin_bem) (void)write_controls_sphere(out_dir);
      const ControlsStudy st = run_controls_study(base, options);
      write_controls_study_files(st, base, out_dir, {});
      j = controls_study_to_json(st, base);
      table = controls_study_table(st);
    } catch (const Interrupted&) {
      if (!poll.signalled) throw;
    }
  }
  if (poll.signalled) throw py::error_already_set();
  py::dict d = to_python(j);
  d["table"] = table;
  d["out_dir"] = out_dir;
  return d;
}

// ---- calibration ----

py::object calibrate_py(const Config& base, const std::optional<std::string>& experiments,
                        const std::string& fit,
                        const std::optional<std::vector<std::string>>& use) {
  const std::vector<FitParameter> params = parse_fit_list(fit);
  const std::vector<Experiment> all =
      experiments ? read_experiments(*experiments) : paper_experiments();
  std::vector<Experiment> used;
  if (!use) {
    used = all;
  } else {
    for (const auto& name : *use) {
      bool found = false;
      for (const auto& e : all) {
        if (e.name == name) {
          used.push_back(e);
          found = true;
        }
      }
      if (!found) {
        throw ConfigError(SourceLocation{"use"}, "", "no experiment named '" + name + "'");
      }
    }
  }
  nlohmann::json j;
  {
    py::gil_scoped_release release;
    j = calibration_to_json(calibrate(base, used, params), used);
  }
  return to_python(j);
}

// As `wavebuoy validate --json` (the library's validate_prototype): calibrate G and K_P on the
// first experiment, predict every experiment with the fit, and the paper's highlighted ratios.
py::object validate_py(const Config& base, const std::optional<std::string>& experiments) {
  const std::vector<Experiment> all =
      experiments ? read_experiments(*experiments) : paper_experiments();
  if (all.size() < 2) {
    throw ConfigError(SourceLocation{experiments.value_or("")}, "",
                      "validate needs at least 2 experiments");
  }
  nlohmann::json j;
  {
    py::gil_scoped_release release;
    j = validate_prototype(base, all).json;
  }
  return to_python(j);
}

// ---- design optimization and power matrices ----

// Runs f (which must not touch Python objects) on a worker thread with the GIL released, while
// the calling thread checks for signals every 50 ms: Ctrl-C asks the library to stop
// (engine.hpp's request_stop, polled between cases and NLopt evaluations), waits for the worker
// and raises KeyboardInterrupt. The computation's own exceptions are rethrown as they are.
template <class F>
auto run_interruptible(F f) -> decltype(f()) {
  using R = decltype(f());
  std::packaged_task<R()> task(std::move(f));
  std::future<R> result = task.get_future();
  bool signalled = false;
  {
    py::gil_scoped_release release;
    std::thread worker(std::move(task));
    while (result.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      if (signalled) continue;
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        signalled = true;
        request_stop();
      }
    }
    worker.join();
    if (signalled) clear_stop();
  }
  if (signalled) {
    try {
      (void)result.get();
    } catch (...) {
      // The computation's Interrupted (or what it was doing): the signal's exception wins.
    }
    throw py::error_already_set();
  }
  return result.get();
}

// As `wavebuoy optimize --json` (and --history FILE).
py::object optimize_py(const Config& base, const std::vector<std::string>& params,
                       const std::string& objective, const std::vector<std::string>& constraints,
                       const OptimizeOptions& options, const std::optional<std::string>& history) {
  const SimulationProblem problem =
      make_design_problem(base, params, parse_objective(objective), constraints);
  const nlohmann::json j = run_interruptible([&] {
    const OptimizeResult r = optimize(problem, options);
    if (history) write_file_atomic(*history, history_to_csv(r, problem));
    return optimize_to_json(r, problem);
  });
  return to_python(j);
}

// As `wavebuoy optimize --objective aep --ndbc FILE --json` (and --history FILE): site.hpp's
// optimize_site, the site's record read with the GIL released too.
py::object optimize_site_py(const Config& base, const std::vector<std::string>& params,
                            const std::vector<std::string>& constraints,
                            const OptimizeOptions& options, SiteStudyOptions site,
                            const std::optional<std::string>& history) {
  if (site.ndbc.empty()) {
    throw ConfigError(SourceLocation{"objective='aep'"}, "",
                      "the annual energy needs the site's NDBC record (ndbc=PATH)");
  }
  site.python_names = true;
  const PeriodSource source = parse_period_source(site.period);
  std::vector<DesignParameter> ps;
  for (const auto& p : params) ps.push_back(parse_parameter(p));
  std::vector<Constraint> cs;
  std::vector<std::string> named;
  for (const auto& c : constraints) {
    cs.push_back(parse_constraint(c, site_problem_outputs()));
    named.push_back(cs.back().output);
  }
  const nlohmann::json j = run_interruptible([&] {
    SiteStudy st = prepare_site_study(site, base, named, "objective='aep'");
    SiteOptimizeOptions so;
    so.run = options;
    so.aep = st.aep;
    so.loads = std::move(st.loads);
    const SiteOptimizeResult r = optimize_site(base, st.table, ps, cs, so);
    if (history) write_file_atomic(*history, history_to_csv(r.result, r.problem));
    return site_optimize_json(r, site.ndbc, source);
  });
  return to_python(j);
}

// As `wavebuoy optimize --objective OUTPUT --ndbc FILE --json` for a site output (a design load,
// minimised when bare; annual_energy_kwh, ...): the search over the site problem.
py::object optimize_site_output_py(const Config& base, const std::vector<std::string>& params,
                                   const std::string& objective,
                                   const std::vector<std::string>& constraints,
                                   const OptimizeOptions& options, SiteStudyOptions site,
                                   const std::optional<std::string>& history) {
  site.python_names = true;
  std::vector<DesignParameter> ps;
  for (const auto& p : params) ps.push_back(parse_parameter(p));
  const Objective ob = parse_site_objective(objective);
  std::vector<Constraint> cs;
  std::vector<std::string> named{ob.output};
  for (const auto& c : constraints) {
    cs.push_back(parse_constraint(c, site_problem_outputs()));
    named.push_back(cs.back().output);
  }
  const nlohmann::json j = run_interruptible([&] {
    const SimulationProblem problem =
        site_problem(base, ps, ob, cs, prepare_site_study(site, base, named, "objective"));
    const OptimizeResult r = optimize(problem, options);
    if (history) write_file_atomic(*history, history_to_csv(r, problem));
    nlohmann::json doc = optimize_to_json(r, problem);
    doc["site"] = site_study_json(site);
    return doc;
  });
  return to_python(j);
}

// As `wavebuoy pareto --json` (and --out FILE).
py::object pareto_py(const Config& base, const std::vector<std::string>& params,
                     const std::vector<std::string>& objectives,
                     const std::vector<std::string>& constraints, ParetoOptions options,
                     const std::optional<std::string>& out, std::optional<SiteStudyOptions> site) {
  if (site) {
    // A front at the site (docs/guide/survival.md): the objectives may name the site outputs.
    site->python_names = true;
    for (const auto& spec : objectives) options.objectives.push_back(parse_site_objective(spec));
    std::vector<DesignParameter> ps;
    for (const auto& p : params) ps.push_back(parse_parameter(p));
    std::vector<Constraint> cs;
    std::vector<std::string> named;
    for (const auto& o : options.objectives) named.push_back(o.output);
    for (const auto& c : constraints) {
      cs.push_back(parse_constraint(c, site_problem_outputs()));
      named.push_back(cs.back().output);
    }
    const nlohmann::json j = run_interruptible([&] {
      const SimulationProblem problem =
          site_problem(base, ps, options.objectives.empty() ? Objective{} : options.objectives[0],
                       cs, prepare_site_study(*site, base, named, "pareto"));
      const ParetoResult r = pareto_front(problem, options);
      if (out) write_file_atomic(*out, pareto_to_csv(r, problem));
      nlohmann::json doc = pareto_to_json(r, problem);
      doc["site"] = site_study_json(*site);
      return doc;
    });
    return to_python(j);
  }
  for (const auto& spec : objectives) options.objectives.push_back(parse_objective(spec));
  const SimulationProblem problem = make_design_problem(
      base, params, options.objectives.empty() ? Objective{} : options.objectives[0], constraints);
  const nlohmann::json j = run_interruptible([&] {
    const ParetoResult r = pareto_front(problem, options);
    if (out) write_file_atomic(*out, pareto_to_csv(r, problem));
    return pareto_to_json(r, problem);
  });
  return to_python(j);
}

py::array_t<double> grid_array(const std::vector<double>& v, std::size_t rows, std::size_t cols) {
  py::array_t<double> a({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// run_power_matrix (through run_sweep; the per-run CSV in `runs_out` or a scratch folder).
py::dict matrix_py(const Config& design, const std::string& hs, const std::string& te, int seeds,
                   double duration, unsigned threads, const std::optional<std::string>& runs_out,
                   bool resume) {
  MatrixOptions mo;
  mo.hs = parse_axis("wave.hs=" + hs).values;
  mo.te = parse_axis("wave.te=" + te).values;
  if (seeds < 1) throw ConfigError(SourceLocation{"seeds"}, "", "seeds must be >= 1");
  mo.seeds = seeds;
  mo.duration = duration;
  mo.threads = threads;
  mo.resume = resume;
  std::optional<ScratchDir> scratch;
  if (runs_out) {
    mo.runs_out = *runs_out;
  } else {
    scratch.emplace();
    mo.runs_out = (scratch->path / "matrix.runs.csv").string();
  }
  MatrixReport r;
  nlohmann::json j;
  std::tie(r, j) = run_interruptible([&] {
    MatrixReport m = run_power_matrix(design, mo);
    nlohmann::json mj = power_matrix_json(m.matrix);
    return std::make_pair(std::move(m), std::move(mj));
  });
  const PowerMatrix& m = r.matrix;
  py::dict d;
  d["json"] = to_python(j);
  d["hs"] = m.hs;
  d["te"] = m.te;
  d["seeds"] = m.seeds;
  d["width"] = m.width;
  d["power"] = grid_array(m.power, m.hs.size(), m.te.size());
  d["spread"] = grid_array(m.spread, m.hs.size(), m.te.size());
  d["flux"] = grid_array(m.flux, m.hs.size(), m.te.size());
  d["capture"] = grid_array(m.capture, m.hs.size(), m.te.size());
  d["csv"] = power_matrix_csv(m);
  d["runs"] = r.runs;
  d["computed"] = r.computed;
  d["wall_s"] = r.wall_s;
  d["threads"] = r.threads;
  return d;
}

// ---- survival and site loads (docs/model.md §19.5, §19.6) ----

py::object survival_py(const Config& design, const std::optional<std::string>& ndbc,
                       const std::optional<std::vector<double>>& contour_hm0,
                       const std::optional<std::vector<double>>& contour_te,
                       const std::string& period, const std::string& method, double return_period,
                       double sea_state_duration, int points, int seeds, double duration,
                       const std::string& extreme_method, double quantile, double block,
                       unsigned threads, const std::optional<std::string>& runs_out, bool resume) {
  SurvivalOptions o;
  o.method = parse_survival_method(method);
  o.return_period_years = return_period;
  o.sea_state_duration_s = sea_state_duration;
  o.points = points;
  o.seeds = seeds;
  o.duration = duration;
  o.extreme.method = extreme_method;
  o.extreme.quantile = quantile;
  o.extreme.block_s = block;
  o.threads = threads;
  o.resume = resume;
  check_survival_options(o);
  if (ndbc.has_value() == contour_hm0.has_value()) {
    throw ConfigError(SourceLocation{"survival"}, "", "give ndbc= or contour=(hm0, te)");
  }
  std::optional<ScratchDir> scratch;
  if (runs_out) {
    o.runs_out = *runs_out;
  } else {
    scratch.emplace();
    o.runs_out = (scratch->path / "survival.runs.csv").string();
  }
  const nlohmann::json j = run_interruptible([&] {
    if (contour_hm0) {
      return survival_json(run_survival_on_contour(design, *contour_hm0, *contour_te, o));
    }
    const PeriodSource ps = parse_period_source(period);
    const SiteSeaStates rec = read_site_sea_states(*ndbc, design, ps, "ndbc");
    const ScatterTable site = read_site(*ndbc, design, ps, "ndbc");
    return survival_json(run_survival(design, rec, site, o));
  });
  return to_python(j);
}

py::object site_loads_py(const Config& design, const std::string& ndbc, const std::string& period,
                         double m, double life_years, int bins, double sn_k, double sn_k_torque,
                         const std::optional<std::pair<double, double>>& sn_reference,
                         const std::optional<std::pair<double, double>>& sn_reference_torque,
                         int seeds, double duration, unsigned threads,
                         const std::optional<std::string>& runs_out, bool resume) {
  SiteLoadsOptions o;
  o.m = m;
  o.life_years = life_years;
  o.bins = bins;
  o.sn_tension.k = sn_k;
  o.sn_torque.k = sn_k_torque;
  if (sn_reference) std::tie(o.sn_tension.s, o.sn_tension.n) = *sn_reference;
  if (sn_reference_torque) std::tie(o.sn_torque.s, o.sn_torque.n) = *sn_reference_torque;
  o.seeds = seeds;
  o.duration = duration;
  o.threads = threads;
  o.resume = resume;
  check_site_loads_options(o);
  std::optional<ScratchDir> scratch;
  if (runs_out) {
    o.runs_out = *runs_out;
  } else {
    scratch.emplace();
    o.runs_out = (scratch->path / "loads.runs.csv").string();
  }
  const nlohmann::json j = run_interruptible([&] {
    const ScatterTable site = read_site(ndbc, design, parse_period_source(period), "ndbc");
    return site_loads_json(run_site_loads(design, site, o));
  });
  return to_python(j);
}

// ---- schema ----

py::list schema_py() {
  py::list out;
  for (const KeySpec& k : config_schema()) {
    py::dict d;
    d["key"] = k.key;
    d["kind"] = std::string(kind_name(k.kind));
    d["unit"] = k.unit;
    d["doc"] = k.doc;
    d["choices"] = k.choices;
    // An integer key's bounds as Python ints, like its value in Config.to_dict().
    const auto bound = [&](bool has, double v) {
      if (!has) return py::object(py::none());
      if (k.kind == KeySpec::Kind::integer) return py::object(py::int_(static_cast<long long>(v)));
      return py::object(py::float_(v));
    };
    d["min"] = bound(k.has_min, k.min);
    d["max"] = bound(k.has_max, k.max);
    d["min_inclusive"] = k.min_inclusive;
    d["max_inclusive"] = k.max_inclusive;
    out.append(d);
  }
  return out;
}

// ---- exceptions ----

PyObject* config_error_type = nullptr;
PyObject* numerical_error_type = nullptr;

void raise_with(PyObject* type, const char* what,
                const std::vector<std::pair<const char*, py::object>>& attrs) {
  py::object exc = py::reinterpret_borrow<py::object>(type)(py::str(what));
  for (const auto& [name, value] : attrs) exc.attr(name) = value;
  PyErr_SetObject(type, exc.ptr());
}

}  // namespace

void define_stats(py::module_& m);  // stats.cpp

void define_module(py::module_& m) {
  m.doc() =
      "wavebuoy's C++ core (the library the wavebuoy command-line program is built on). Use the "
      "`wavebuoy` package, not this module, directly.";
  m.attr("__version__") = version_string;

  // ConfigError -> wavebuoy.ConfigError (a ValueError), NumericalError -> wavebuoy.NumericalError
  // (a RuntimeError), IoError -> OSError, Interrupted -> KeyboardInterrupt. The message is the
  // library's, as the CLI prints it.
  config_error_type = PyErr_NewExceptionWithDoc(
      "wavebuoy._core.ConfigError",
      "Bad configuration (unknown key, wrong type, value out of range, inconsistent parameters). "
      "str() is the CLI's message with its location; attributes: key, location, message.",
      PyExc_ValueError, nullptr);
  numerical_error_type = PyErr_NewExceptionWithDoc(
      "wavebuoy._core.NumericalError",
      "The integration failed (NaN/Inf, runaway state, switching that does not settle); str() "
      "names the time and the state; attribute: time.",
      PyExc_RuntimeError, nullptr);
  m.attr("ConfigError") = py::reinterpret_borrow<py::object>(config_error_type);
  m.attr("NumericalError") = py::reinterpret_borrow<py::object>(numerical_error_type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      raise_with(config_error_type, e.what(),
                 {{"key", py::str(e.key())},
                  {"location", py::str(e.where().str())},
                  {"message", py::str(e.message())}});
    } catch (const NumericalError& e) {
      raise_with(numerical_error_type, e.what(), {{"time", py::float_(e.time())}});
    } catch (const IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });

  py::class_<Config>(m, "Config", "A complete, validated run configuration (opaque).")
      .def(
          "to_dict", [](const Config& c) { return to_python(config_to_json(c)); },
          "The configuration as a nested dict {section: {key: value}} (as the TOML file).")
      .def("to_toml", &config_to_toml, py::arg("with_comments") = true,
           "The configuration as TOML text (`wavebuoy config`).")
      .def("get_text", &get_text, py::arg("key"), "One key's value as TOML text.");

  py::class_<ConfigBuilder>(m, "ConfigBuilder",
                            "Layers of a configuration: defaults, files, strings, dicts, "
                            "overrides; remembers where each key was set.")
      .def(py::init<>())
      .def("load_file", &ConfigBuilder::load_file, py::arg("path"),
           py::arg("label") = "configuration file", "Load a TOML file.")
      .def("load_string", &ConfigBuilder::load_string, py::arg("toml"), py::arg("origin"),
           "Load TOML text; `origin` names it in messages.")
      .def(
          "load_dict",
          [](ConfigBuilder& b, py::handle object, const std::string& origin) {
            b.load_json(to_json(object), origin);
          },
          py::arg("object"), py::arg("origin"),
          "Load a nested dict {section: {key: value}} (dotted keys allowed at the top level).")
      .def(
          "set_value",
          [](ConfigBuilder& b, const std::string& key, py::handle value,
             const std::string& origin) {
            nlohmann::json j = nlohmann::json::object();
            j[key] = to_json(value);
            b.load_json(j, origin);
          },
          py::arg("key"), py::arg("value"), py::arg("origin"),
          "Set one dotted key to a Python value; `origin` names it in messages.")
      .def("apply_override", &ConfigBuilder::apply_override, py::arg("assignment"),
           py::arg("label") = "set",
           "An assignment 'section.key=value' (value as TOML or a bare word), located at "
           "'LABEL section.key=value' in messages.")
      .def("build", &ConfigBuilder::build,
           "Cross-key validation, then the effective configuration.")
      .def(
          "location_of",
          [](const ConfigBuilder& b, const std::string& key) { return b.location_of(key).str(); },
          py::arg("key"), "Where a key was last set ('default' if never).");

  m.def("layered_builder", &layered_builder_py, py::arg("base"), py::arg("config"),
        py::arg("overrides"),
        "The library's layering: base (assignment, label) pairs, then config (None or (form "
        "'file' | 'toml' | 'dict', value, origin)), then overrides ((key, value, label), or an "
        "exception raised in its turn). Returns the ConfigBuilder (not yet validated).");
  py::class_<control::Measurement>(m, "Measurement",
                                   "What a user-defined controller measures at a tick "
                                   "(docs/model.md §17.3; SI units, z up)")
      .def_readonly("t", &control::Measurement::t)
      .def_readonly("z", &control::Measurement::z)
      .def_readonly("z_eq", &control::Measurement::z_eq)
      .def_readonly("zdot", &control::Measurement::zdot)
      .def_readonly("eta", &control::Measurement::eta)
      .def_readonly("excitation_force", &control::Measurement::excitation_force)
      .def_readonly("radiation_force", &control::Measurement::radiation_force)
      .def_readonly("pto_force", &control::Measurement::pto_force)
      .def_readonly("tick", &control::Measurement::tick);
  m.def("simulate", &simulate_py, py::arg("config"), py::arg("timeseries") = true,
        py::arg("controller") = py::none(),
        "Run one case (GIL released). Returns (summary dict as `simulate --json`, time-series "
        "dict of arrays or None).");
  m.def("hull", &hull_py, py::arg("config"), py::arg("draft") = py::none(),
        py::arg("panels") = 2000, py::arg("stl") = py::none(), py::arg("gdf") = py::none(),
        py::arg("nemoh") = py::none(), py::arg("stl_ascii") = false,
        "The hull at its draft as `wavebuoy hull --json` (dict), and its wetted-surface meshes "
        "(STL, WAMIT GDF, Nemoh) written to the paths given (key 'mesh' then describes them).");
  m.def("bench", &bench_py, py::arg("builder"), py::arg("timeseries") = true,
        py::arg("tension_input") = py::none(),
        "Run the prototype bench as `wavebuoy bench` (GIL released). Returns (summary dict as "
        "`bench --json`, time-series dict or None).");
  m.def("sweep", &sweep_py, py::arg("config"), py::arg("vary"), py::arg("threads") = 0,
        py::arg("out") = py::none(), py::arg("resume") = false,
        "Run an N-D grid with the library's run_sweep (GIL released). Returns a dict: keys, "
        "names, columns (arrays), cases, computed, wall_s, already_complete, manifest, out.");
  m.def("controls_base_settings", &controls_base_settings, py::arg("bem_file"),
        "The sphere's case of `study controls` as key=value settings (its base layer).");
  m.def("study_controls", &study_controls_py, py::arg("config"), py::arg("out_dir"),
        py::arg("builtin_bem"), py::arg("threads") = 0, py::arg("quick") = false,
        "Run `study controls` into out_dir (GIL released); the study's dict (study.json with "
        "threads and wall times) and its Markdown table.");
  m.def("calibrate", &calibrate_py, py::arg("config"), py::arg("experiments") = py::none(),
        py::arg("fit") = "transmission,generator.power_constant", py::arg("use") = py::none(),
        "Fit parameters to bench measurements (GIL released); the dict of `calibrate --json`.");
  py::class_<OptimizeOptions>(m, "OptimizeOptions", "Options of optimize (optimize.hpp).")
      .def(py::init<>())
      .def_readwrite("method", &OptimizeOptions::method)
      .def_readwrite("global_method", &OptimizeOptions::global)
      .def_readwrite("local_method", &OptimizeOptions::local)
      .def_readwrite("max_evaluations", &OptimizeOptions::max_evaluations)
      .def_readwrite("global_share", &OptimizeOptions::global_share)
      .def_readwrite("seed", &OptimizeOptions::seed)
      .def_readwrite("threads", &OptimizeOptions::threads);
  py::class_<ParetoOptions>(m, "ParetoOptions", "Options of pareto (optimize.hpp).")
      .def(py::init<>())
      .def_readwrite("population", &ParetoOptions::population)
      .def_readwrite("generations", &ParetoOptions::generations)
      .def_readwrite("seed", &ParetoOptions::seed)
      .def_readwrite("threads", &ParetoOptions::threads);
  m.def("optimize", &optimize_py, py::arg("config"), py::arg("params"), py::arg("objective"),
        py::arg("constraints"), py::arg("options"), py::arg("history") = py::none(),
        "Design optimization (grid or NLopt) as `wavebuoy optimize --json` (GIL released).");
  py::class_<SiteStudyOptions>(m, "SiteStudyOptions",
                               "The site and its studies of a site problem (site.hpp).")
      .def(py::init<>())
      .def_readwrite("ndbc", &SiteStudyOptions::ndbc)
      .def_readwrite("period", &SiteStudyOptions::period)
      .def_readwrite("aep_seeds", &SiteStudyOptions::aep_seeds)
      .def_readwrite("aep_duration", &SiteStudyOptions::aep_duration)
      .def_readwrite("survival_points", &SiteStudyOptions::survival_points)
      .def_readwrite("survival_seeds", &SiteStudyOptions::survival_seeds)
      .def_readwrite("survival_duration", &SiteStudyOptions::survival_duration)
      .def_readwrite("return_period", &SiteStudyOptions::return_period)
      .def_readwrite("fatigue_duration", &SiteStudyOptions::fatigue_duration)
      .def_readwrite("fatigue_m", &SiteStudyOptions::fatigue_m);
  m.def("optimize_site", &optimize_site_py, py::arg("config"), py::arg("params"),
        py::arg("constraints"), py::arg("options"), py::arg("site"),
        py::arg("history") = py::none(),
        "Design for a site (optimize_site) as `wavebuoy optimize --objective aep --json` (GIL "
        "released).");
  m.def("optimize_site_output", &optimize_site_output_py, py::arg("config"), py::arg("params"),
        py::arg("objective"), py::arg("constraints"), py::arg("options"), py::arg("site"),
        py::arg("history") = py::none(),
        "`wavebuoy optimize --objective OUTPUT --ndbc FILE --json` for a site output (GIL "
        "released).");
  m.def("pareto", &pareto_py, py::arg("config"), py::arg("params"), py::arg("objectives"),
        py::arg("constraints"), py::arg("options"), py::arg("out") = py::none(),
        py::arg("site") = py::none(),
        "Pareto front of two outputs (NSGA-II) as `wavebuoy pareto --json` (GIL released).");
  m.def("survival", &survival_py, py::arg("config"), py::arg("ndbc"), py::arg("contour_hm0"),
        py::arg("contour_te"), py::arg("period"), py::arg("method"), py::arg("return_period"),
        py::arg("sea_state_duration"), py::arg("points"), py::arg("seeds"), py::arg("duration"),
        py::arg("extreme_method"), py::arg("quantile"), py::arg("block"), py::arg("threads"),
        py::arg("runs_out"), py::arg("resume"),
        "Long-term extremes (run_survival, GIL released): survival_json as a dict");
  m.def("site_loads", &site_loads_py, py::arg("config"), py::arg("ndbc"), py::arg("period"),
        py::arg("m"), py::arg("life_years"), py::arg("bins"), py::arg("sn_k"),
        py::arg("sn_k_torque"), py::arg("sn_reference"), py::arg("sn_reference_torque"),
        py::arg("seeds"), py::arg("duration"), py::arg("threads"), py::arg("runs_out"),
        py::arg("resume"), "Site fatigue (run_site_loads, GIL released): site_loads_json");
  m.def("matrix", &matrix_py, py::arg("config"), py::arg("hs"), py::arg("te"), py::arg("seeds"),
        py::arg("duration"), py::arg("threads") = 0, py::arg("runs_out") = py::none(),
        py::arg("resume") = false,
        "Power matrix over Hm0 x Te (run_power_matrix, GIL released): json (power_matrix_json), "
        "hs, te, power/spread/flux/capture as (hs, te) arrays, csv, runs, computed, wall_s.");
  m.def(
      "check_matrix_sea",
      [](const Config& c, const std::string& where) { check_matrix_sea(c, SourceLocation{where}); },
      py::arg("config"), py::arg("type_location"),
      "ConfigError for a wave.type a power matrix would replace (matrix.hpp).");
  m.def("validate", &validate_py, py::arg("config"), py::arg("experiments") = py::none(),
        "Calibrate on the first experiment, predict the others (GIL released); the dict of "
        "`validate --json`.");
  m.def("prototype_overrides", &prototype_overrides,
        "The prototype set-up as --set assignments (the base of calibrate).");
  m.def("schema", &schema_py, "Every configuration key: key, kind, unit, doc, choices, range.");
  m.def("summary_columns", &sweep_summary_columns, "The summary columns of a sweep row.");
  m.def("write_report", &write_report_py, py::arg("out"), py::arg("items"), py::arg("title") = "",
        "Write the HTML report of `items` to `out` (atomically), as `wavebuoy report`: each item "
        "is a path (read as `wavebuoy report` reads it), a dict (a JSON document: a summary, a "
        "sweep manifest, a matrix's json, an optimize/pareto result) or a tuple (name, [column "
        "names], {name: sequence}) (a CSV table). Returns the report's kind.");
  m.def(
      "mode_names",
      [] {
        std::vector<std::string> names;
        for (Mode mode : {Mode::stuck, Mode::free, Mode::coupled, Mode::sliding}) {
          names.emplace_back(mode_name(mode));
        }
        return names;
      },
      "Names of the drivetrain modes by code (the time series' mode_code).");
  define_stats(m);
}

}  // namespace wavebuoy::python

PYBIND11_MODULE(_core, m) {
  wavebuoy::python::define_module(m);
}
