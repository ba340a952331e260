// Grid sweeps: axes, the table of results, and run_sweep in its parts (validation, sharing between
// processes, the engine's pool, progress, the files' sink).
#include "wavebuoy/study/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/run/inputs.hpp"
#include "wavebuoy/study/engine.hpp"
#include "wavebuoy/study/problem.hpp"
#include "wavebuoy/study/sweep_files.hpp"
#include "wavebuoy/version.hpp"

namespace wavebuoy {

namespace {

// Decimal-friendly grid values: lo + i step rounded to 15 significant digits (0.05 + 7 * 0.01
// gives 0.12, not 0.12000000000000001).
double tidy(double v) {
  const std::string s = fmt::format("{:.15g}", v);
  return std::strtod(s.c_str(), nullptr);
}

}  // namespace

Axis Axis::range(std::string key, double lo, double hi, double step, std::string spec) {
  Axis axis;
  axis.key = std::move(key);
  axis.spec = spec.empty() ? fmt::format("{}={}:{}:{}", axis.key, lo, hi, step) : std::move(spec);
  const SourceLocation where{axis.spec};
  if (!(step > 0.0) || hi < lo)
    throw ConfigError(where, axis.key, "expected LO <= HI and STEP > 0");
  const double n = std::round((hi - lo) / step);
  if (std::abs(lo + n * step - hi) > 1e-9 * std::max({std::abs(lo), std::abs(hi), step})) {
    throw ConfigError(where, axis.key,
                      fmt::format("HI - LO = {} is not a whole number of steps {}", hi - lo, step));
  }
  if (n > kMaxGridCases) {
    throw ConfigError(where, axis.key, "more than 10 million values on one axis");
  }
  for (long i = 0; i <= static_cast<long>(n); ++i) {
    axis.values.push_back(i == static_cast<long>(n) ? hi
                                                    : tidy(lo + static_cast<double>(i) * step));
  }
  return axis;
}

namespace {

// An integer key's axis (wave.seed=0:9:1): every value a whole number in the key's range, checked
// before anything runs.
void check_integer_values(const Axis& axis, const KeySpec& k, const SourceLocation& where) {
  if (k.kind != KeySpec::Kind::integer) return;
  Config probe;
  for (const double v : axis.values) {
    try {
      set_number(probe, axis.key, v);
    } catch (const ConfigError& e) {
      throw ConfigError(where, axis.key, e.message());
    }
  }
}

}  // namespace

Axis parse_axis(std::string_view spec, std::string_view label) {
  const std::string text(spec);
  const SourceLocation where{fmt::format("{} {}", label, text)};
  const std::size_t eq = spec.find('=');
  if (eq == std::string_view::npos) {
    throw ConfigError(where, "", "expected KEY=LO:HI:STEP or KEY=v1,v2,...");
  }
  const std::string key(spec.substr(0, eq));
  const KeySpec* k = find_key(key);
  if (k == nullptr || !is_numeric(k->kind)) {
    throw ConfigError(where, key,
                      fmt::format("cannot vary '{}': not a numeric key (did you mean '{}'?)", key,
                                  suggest_key(key)));
  }
  const std::string expected = key + "=LO:HI:STEP or " + key + "=v1,v2,...";
  auto value = [&](std::string_view t) {
    return parse_spec_number(t, where, key, expected.c_str());
  };
  const std::string_view rest = spec.substr(eq + 1);
  if (rest.find(':') != std::string_view::npos) {
    const std::vector<std::string_view> parts = split_spec(rest, ':');
    if (parts.size() != 3) throw ConfigError(where, key, "expected LO:HI:STEP");
    const double lo = value(parts[0]), hi = value(parts[1]), step = value(parts[2]);
    Axis axis;
    try {
      axis = Axis::range(key, lo, hi, step, text);
    } catch (const ConfigError& e) {
      throw ConfigError(where, key, e.message());
    }
    check_integer_values(axis, *k, where);
    return axis;
  }
  Axis axis;
  axis.key = key;
  axis.spec = text;
  for (const std::string_view v : split_spec(rest, ',')) axis.values.push_back(value(v));
  check_integer_values(axis, *k, where);
  return axis;
}

std::size_t Grid::size() const {
  // Bounded memory: the cases' table (and an optimizer's history) is sized by this product,
  // checked in floating point so that it cannot wrap around.
  double cases = axes.empty() ? 0.0 : 1.0;
  for (const auto& a : axes) cases *= static_cast<double>(a.values.size());
  if (cases > kMaxGridCases) {
    std::string shape;
    for (const auto& a : axes) {
      shape += fmt::format("{}{}", shape.empty() ? "" : " x ", a.values.size());
    }
    throw ConfigError(SourceLocation{axes.front().spec}, axes.front().key,
                      fmt::format("{:.4g} cases ({}) exceed the limit of {:.0e} cases of one study",
                                  cases, shape, kMaxGridCases));
  }
  return static_cast<std::size_t>(cases);
}

std::vector<double> Grid::point(std::size_t index) const {
  std::vector<double> x(axes.size());
  for (std::size_t k = axes.size(); k-- > 0;) {
    const std::size_t n = axes[k].values.size();
    x[k] = axes[k].values[index % n];
    index /= n;
  }
  return x;
}

std::vector<std::string> Grid::keys() const {
  std::vector<std::string> k;
  for (const auto& a : axes) k.push_back(a.key);
  return k;
}

const std::vector<std::string>& sweep_summary_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c;
    for (const auto& o : summary_outputs()) c.emplace_back(o.name);
    return c;
  }();
  return columns;
}

std::vector<double> sweep_values(const Summary& summary) {
  std::vector<double> v;
  v.reserve(summary_outputs().size());
  for (const auto& o : summary_outputs()) v.push_back(o.get(summary));
  return v;
}

// ---- the table ----

SweepTable::SweepTable(const Grid& grid, std::size_t n)
    : keys(grid.keys()), columns(sweep_summary_columns()), rows(n), cells(n * width(), 0.0) {}

SweepTable::SweepTable(const Grid& grid, std::size_t n, std::vector<std::string> cols)
    : keys(grid.keys()), columns(std::move(cols)), rows(n), cells(n * width(), 0.0) {}

std::span<const double> SweepTable::row(std::size_t i) const {
  return {cells.data() + i * width(), width()};
}

std::span<double> SweepTable::row(std::size_t i) {
  return {cells.data() + i * width(), width()};
}

std::size_t SweepTable::column_index(std::string_view name) const {
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (keys[k] == name) return k;
  }
  for (std::size_t k = 0; k < columns.size(); ++k) {
    if (columns[k] == name) return keys.size() + k;
  }
  throw std::out_of_range(fmt::format("the sweep has no column '{}'", std::string(name)));
}

std::vector<double> SweepTable::column(std::string_view name) const {
  const std::size_t k = column_index(name);
  std::vector<double> v(rows);
  for (std::size_t i = 0; i < rows; ++i) v[i] = cells[i * width() + k];
  return v;
}

double SweepTable::at(std::size_t i, std::string_view name) const {
  return cells[i * width() + column_index(name)];
}

std::string sweep_csv_header(const SweepTable& table) {
  std::string h;
  for (const auto& k : table.keys) h += k + ",";
  for (const auto& c : table.columns) h += c + ",";
  h.back() = '\n';
  return h;
}

std::string sweep_csv_row(std::span<const double> row) {
  std::string r;
  for (const double v : row) {
    fmt::format_to(std::back_inserter(r), "{}", v);
    r += ',';
  }
  r.back() = '\n';
  return r;
}

std::string sweep_csv(const SweepTable& table) {
  std::string csv = sweep_csv_header(table);
  for (std::size_t i = 0; i < table.rows; ++i) csv += sweep_csv_row(table.row(i));
  return csv;
}

// ---- run_sweep, in its parts ----

namespace {

// docs/model.md §14.5: the base configuration's radiation fit for the metadata (null when the
// base itself is no case and its radius does not fit the database: the cases were checked).
nlohmann::json base_radiation_fit(const Config& base) {
  try {
    return radiation_fit_json(base);
  } catch (const ConfigError&) {
    return nullptr;
  }
}

// Validation: every case must be a valid configuration before anything runs (on every rank
// alike), its BEM database one of the buoy with an accepted fit (check_hydro_inputs: read and
// fitted once per file and radius); the message names the case's key values.
void validate_cases(const SimulationProblem& problem, const Grid& grid) {
  const std::vector<std::string> keys = grid.keys();
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const std::vector<double> x = grid.point(i);
    try {
      const Config c = problem.configure(x);
      validate(c);
      check_hydro_inputs(c);
    } catch (const ConfigError& e) {
      std::string where = "sweep case";
      for (std::size_t k = 0; k < keys.size(); ++k) where += fmt::format(" {}={}", keys[k], x[k]);
      throw ConfigError(SourceLocation{where}, e.key(), e.message());
    }
  }
}

[[noreturn]] void rethrow_remote(int kind, const std::string& message) {
  switch (static_cast<SweepFailure>(kind)) {
    case SweepFailure::config:
      throw ConfigError(SourceLocation{}, "", message);
    case SweepFailure::numerical:
      throw NumericalError(0.0, message);
    case SweepFailure::io:
      throw IoError(message);
    case SweepFailure::interrupted:
      throw Interrupted(message);
    default:
      throw std::runtime_error(message);
  }
}

std::pair<int, std::string> classify(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const ConfigError& x) {
    return {static_cast<int>(SweepFailure::config), x.what()};
  } catch (const NumericalError& x) {
    return {static_cast<int>(SweepFailure::numerical), x.what()};
  } catch (const IoError& x) {
    return {static_cast<int>(SweepFailure::io), x.what()};
  } catch (const Interrupted& x) {
    return {static_cast<int>(SweepFailure::interrupted), x.what()};
  } catch (const std::exception& x) {
    return {static_cast<int>(SweepFailure::other), x.what()};
  } catch (...) {
    return {static_cast<int>(SweepFailure::other), "unknown error"};
  }
}

// Sharing: the root's cases still to do, broadcast to every rank; this rank's share is every
// size-th of them.
std::vector<std::size_t> share_cases(SweepTransport* net, bool root_ok,
                                     std::vector<std::size_t>& todo) {
  if (net) {
    bool ok = root_ok;
    net->broadcast(todo, ok);
    if (!ok) throw std::runtime_error("the root rank failed before the sweep started");
  }
  const std::size_t rank = net ? static_cast<std::size_t>(net->rank()) : 0;
  const std::size_t ranks = net ? static_cast<std::size_t>(net->size()) : 1;
  std::vector<std::size_t> mine;
  for (std::size_t k = rank; k < todo.size(); k += ranks) mine.push_back(todo[k]);
  return mine;
}

// The pool's size: all cores (shared by the ranks on this machine), at most one per case.
unsigned pool_threads(const SweepOptions& opt, std::size_t cases) {
  const int local = opt.transport ? std::max(1, opt.transport->local_size()) : 1;
  unsigned threads = opt.threads;
  if (threads == 0) {
    threads = std::max(1u, std::thread::hardware_concurrency() / static_cast<unsigned>(local));
  }
  return static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(1, cases)));
}

// What the sweep is (its grid, base configuration, columns), never how this run went: the run
// statistics (cases computed now, threads, ranks, wall time) are the caller's to print, so that a
// resumed sweep writes the same manifest, byte for byte, as an uninterrupted one.
nlohmann::json sweep_manifest(const Grid& grid, const Config& base, const SweepTable& table,
                              const std::string& print, const std::string& out,
                              std::size_t /*computed*/, unsigned /*threads*/, int /*ranks*/,
                              double /*wall_s*/) {
  nlohmann::json grid_json = nlohmann::json::array();
  for (const auto& a : grid.axes) {
    grid_json.push_back({{"key", a.key},
                         {"spec", a.spec},
                         {"count", a.values.size()},
                         {"first", a.values.front()},
                         {"last", a.values.back()}});
  }
  nlohmann::json cols = nlohmann::json::array();
  for (const auto& k : table.keys) cols.push_back(k);
  for (const auto& c : table.columns) cols.push_back(c);
  return {{"version", version_string},
          {"fingerprint", print},
          {"csv", std::filesystem::path(out).filename().string()},
          {"cases", table.rows},
          {"grid", grid_json},
          {"base_config", config_to_json(base)},
          {"radiation_fit", base_radiation_fit(base)},
          {"columns", cols}};
}

}  // namespace

SweepReport run_sweep(const Config& base, const Grid& grid, const SweepOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  if (grid.axes.empty()) throw ConfigError(SourceLocation{"sweep"}, "", "nothing to vary");
  SweepTransport* net = opt.transport;
  const bool root = !net || net->rank() == 0;
  const int ranks = net ? net->size() : 1;
  const CaseEvaluator* custom = opt.evaluator;
  // The run summaries' problem (a custom evaluator's cases are the caller's: no keys to set).
  const SimulationProblem problem(base, custom ? std::vector<std::string>{} : grid.keys());
  const std::size_t total = grid.size();
  if (!custom) validate_cases(problem, grid);

  SweepReport report;
  report.cases = total;
  report.root = root;
  SweepTable table = custom ? SweepTable(grid, root ? total : 0, custom->columns)
                            : SweepTable(grid, root ? total : 0);
  std::vector<bool> have(root ? total : 0, false);
  std::optional<SweepFiles> files;
  std::vector<std::size_t> todo;
  if (root) {
    bool ok = true;
    try {
      if (!opt.out.empty()) {
        files.emplace(opt.out, grid, base, custom);
        SweepFiles::Resumed r = files->open(opt.resume, table);
        report.already_complete = r.complete;
        report.manifest = std::move(r.manifest);
        have = std::move(r.done);
      }
    } catch (...) {
      ok = false;
      if (net) share_cases(net, ok, todo);
      throw;
    }
    if (!report.already_complete) {
      for (std::size_t i = 0; i < total; ++i) {
        if (!have[i]) todo.push_back(i);
      }
    }
  }
  const std::vector<std::size_t> mine = share_cases(net, true, todo);
  report.threads = pool_threads(opt, mine.size());

  // Progress: the root takes each finished row (its own and the other ranks'), journals it and
  // reports it; the other ranks send theirs to the root.
  std::size_t done = 0;
  for (std::size_t i = 0; i < have.size(); ++i) done += have[i] ? 1 : 0;
  std::size_t computed = 0;  // rows finished this run (all ranks, on the root)
  auto take_row = [&](std::size_t index, std::span<const double> values) {
    if (index >= total || values.size() != table.columns.size()) {
      throw std::runtime_error(fmt::format("a rank sent a malformed row for case {}", index));
    }
    std::span<double> row = table.row(index);
    const std::vector<double> x = grid.point(index);
    std::copy(x.begin(), x.end(), row.begin());
    std::copy(values.begin(), values.end(), row.begin() + static_cast<std::ptrdiff_t>(x.size()));
    if (!have[index]) ++done;
    have[index] = true;
    ++computed;
    if (files) files->append(index, row);
    if (opt.progress && !opt.progress(done, total, computed)) {
      report.interrupted = true;
      return false;
    }
    return true;
  };
  int ranks_done = 1;  // the root counts itself; the others report `done`
  std::exception_ptr remote;
  // The other ranks' rows, polled by the root; false once one of them failed.
  auto poll_ranks = [&] {
    for (;;) {
      SweepTransport::Message m = net->poll();
      switch (m.type) {
        case SweepTransport::Message::Type::none:
          return true;
        case SweepTransport::Message::Type::row:
          if (!take_row(m.index, m.values)) return false;
          break;
        case SweepTransport::Message::Type::done:
          ++ranks_done;
          break;
        case SweepTransport::Message::Type::failure:
          try {
            rethrow_remote(m.kind, m.text);
          } catch (...) {
            remote = std::current_exception();
          }
          return false;
      }
    }
  };

  // The pool: this rank's cases through the evaluation engine, four at a time.
  std::vector<Evaluation> results;
  std::vector<std::vector<double>> custom_rows(custom ? mine.size() : 0);
  EngineHooks hooks;
  hooks.tick = std::chrono::milliseconds(net ? 2 : 200);
  hooks.on_chunk = [&](std::size_t first, std::size_t count) {
    for (std::size_t j = first; j < first + count; ++j) {
      const std::vector<double> values =
          custom ? std::move(custom_rows[j]) : sweep_values(results[j].figures.summary);
      if (root) {
        if (!take_row(mine[j], values)) return false;
      } else {
        net->send_row(mine[j], values);
      }
    }
    return true;
  };
  hooks.idle = [&] {
    if (files) files->flush();
    return !(root && net) || poll_ranks();
  };
  bool completed = true;
  try {
    if (custom) {
      // One case per chunk: a custom case is one long study run (no SIMD batch).
      completed = run_chunks(
          mine.size(), 1, report.threads,
          [&](std::size_t first, std::size_t count) {
            for (std::size_t j = first; j < first + count; ++j) {
              std::vector<double> v = custom->evaluate(grid.point(mine[j]));
              if (v.size() != custom->columns.size()) {
                throw std::logic_error("a case evaluator returned the wrong number of values");
              }
              custom_rows[j] = std::move(v);
            }
          },
          hooks);
    } else {
      completed = evaluate_parallel(
          problem, mine.size(), [&](std::size_t j) { return grid.point(mine[j]); }, report.threads,
          results, hooks);
    }
    // The root waits for the other ranks' rows.
    while (completed && root && net && (ranks_done < ranks || computed < todo.size())) {
      completed = poll_ranks();
      if (files) files->flush();
      if (completed) std::this_thread::sleep_for(hooks.tick);
    }
  } catch (...) {
    // A numerical failure names its case ("case pto.inertia=0.1: ...", SimulationProblem):
    // "sweep case ...", of the same type (exit 3).
    std::exception_ptr failure = std::current_exception();
    try {
      std::rethrow_exception(failure);
    } catch (const NumericalError& e) {
      failure = std::make_exception_ptr(NumericalError(e.time(), std::string("sweep ") + e.what()));
    } catch (...) {
    }
    if (!root) {
      const auto [kind, message] = classify(failure);
      net->send_failure(kind, message);
    }
    std::rethrow_exception(failure);
  }
  // Stopped by request_stop() (no hook said so): interrupted, the journal kept.
  if (!completed) report.interrupted = true;
  if (!root) {
    net->send_done();
    report.computed = mine.size();
    report.wall_s = elapsed();
    return report;
  }
  if (files) files->flush();
  if (remote) std::rethrow_exception(remote);
  report.computed = computed;
  if (report.interrupted) {
    report.wall_s = elapsed();
    return report;
  }
  report.table = std::move(table);
  if (report.already_complete) return report;

  // Output: the CSV and the manifest.
  report.wall_s = elapsed();
  report.manifest =
      sweep_manifest(grid, base, report.table,
                     files ? files->fingerprint() : sweep_fingerprint(grid, base, custom), opt.out,
                     computed, report.threads, ranks, report.wall_s);
  if (files) files->finish(report.table, report.manifest);
  return report;
}

}  // namespace wavebuoy
