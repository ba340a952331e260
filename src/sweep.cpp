// Grid sweeps: parsing, the problem type, parallel evaluation, the resumable journal.
#include "wavebuoy/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

#include "wavebuoy/errors.hpp"
#include "wavebuoy/io.hpp"
#include "wavebuoy/version.hpp"

namespace wavebuoy {

namespace {

double parse_value(std::string_view text, const SourceLocation& where, const std::string& key) {
  std::size_t a = 0, b = text.size();
  while (a < b && text[a] == ' ') ++a;
  while (b > a && text[b - 1] == ' ') --b;
  const std::string_view t = text.substr(a, b - a);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || ptr != t.data() + t.size() || t.empty() || !std::isfinite(v)) {
    throw ConfigError(where, key,
                      fmt::format("'{}' is not a number (expected {}=LO:HI:STEP or "
                                  "{}=v1,v2,...)",
                                  std::string(t), key, key));
  }
  return v;
}

// Decimal-friendly grid values: lo + i step rounded to 15 significant digits (0.05 + 7 * 0.01
// gives 0.12, not 0.12000000000000001).
double tidy(double v) {
  const std::string s = fmt::format("{:.15g}", v);
  return std::strtod(s.c_str(), nullptr);
}

// FNV-1a: a stable fingerprint of what a journal belongs to.
std::string fingerprint(std::string_view text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return fmt::format("{:016x}", h);
}

std::string number(double v) {
  return fmt::format("{}", v);
}

}  // namespace

Axis parse_axis(std::string_view spec) {
  Axis axis;
  axis.spec = std::string(spec);
  const SourceLocation where{"--vary " + axis.spec};
  const std::size_t eq = spec.find('=');
  if (eq == std::string_view::npos) {
    throw ConfigError(where, "", "expected KEY=LO:HI:STEP or KEY=v1,v2,...");
  }
  axis.key = std::string(spec.substr(0, eq));
  const KeySpec* k = find_key(axis.key);
  if (k == nullptr || k->kind != KeySpec::Kind::real) {
    throw ConfigError(where, axis.key,
                      fmt::format("cannot vary '{}': not a numeric key (did you mean '{}'?)",
                                  axis.key, suggest_key(axis.key)));
  }
  const std::string_view rest = spec.substr(eq + 1);
  if (rest.find(':') != std::string_view::npos) {
    std::vector<std::string_view> parts;
    std::size_t start = 0;
    for (;;) {
      const std::size_t c = rest.find(':', start);
      parts.push_back(rest.substr(start, c == std::string_view::npos ? rest.npos : c - start));
      if (c == std::string_view::npos) break;
      start = c + 1;
    }
    if (parts.size() != 3) throw ConfigError(where, axis.key, "expected LO:HI:STEP");
    const double lo = parse_value(parts[0], where, axis.key);
    const double hi = parse_value(parts[1], where, axis.key);
    const double step = parse_value(parts[2], where, axis.key);
    if (!(step > 0.0) || hi < lo) {
      throw ConfigError(where, axis.key, "expected LO <= HI and STEP > 0");
    }
    const double n = std::round((hi - lo) / step);
    if (std::abs(lo + n * step - hi) > 1e-9 * std::max({std::abs(lo), std::abs(hi), step})) {
      throw ConfigError(
          where, axis.key,
          fmt::format("HI - LO = {} is not a whole number of steps {}", hi - lo, step));
    }
    if (n > 1e7) throw ConfigError(where, axis.key, "more than 10 million values on one axis");
    for (long i = 0; i <= static_cast<long>(n); ++i) {
      axis.values.push_back(i == static_cast<long>(n) ? hi
                                                      : tidy(lo + static_cast<double>(i) * step));
    }
  } else {
    std::size_t start = 0;
    for (;;) {
      const std::size_t c = rest.find(',', start);
      axis.values.push_back(
          parse_value(rest.substr(start, c == std::string_view::npos ? rest.npos : c - start),
                      where, axis.key));
      if (c == std::string_view::npos) break;
      start = c + 1;
    }
  }
  return axis;
}

std::size_t Grid::size() const {
  std::size_t n = axes.empty() ? 0 : 1;
  for (const auto& a : axes) n *= a.values.size();
  return n;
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

SimulationProblem::SimulationProblem(Config base, std::vector<std::string> keys,
                                     std::vector<double> lower, std::vector<double> upper)
    : base_(std::move(base)),
      keys_(std::move(keys)),
      lower_(std::move(lower)),
      upper_(std::move(upper)) {}

std::pair<std::vector<double>, std::vector<double>> SimulationProblem::bounds() const {
  return {lower_, upper_};
}

Config SimulationProblem::configure(const std::vector<double>& x) const {
  Config c = base_;
  for (std::size_t i = 0; i < keys_.size(); ++i) set_number(c, keys_[i], x[i]);
  return c;
}

Summary SimulationProblem::evaluate(const std::vector<double>& x) const {
  return simulate(configure(x)).summary;
}

std::vector<double> SimulationProblem::fitness(const std::vector<double>& x) const {
  return {-evaluate(x).mean_electrical_power_w};
}

const std::vector<std::string>& sweep_summary_columns() {
  static const std::vector<std::string> columns = {"mean_electrical_power_w",
                                                   "electrical_energy_j",
                                                   "mean_generator_input_w",
                                                   "absorbed_energy_j",
                                                   "mean_absorbed_power_w",
                                                   "peak_tension_n",
                                                   "mean_tension_n",
                                                   "mean_rpm",
                                                   "peak_rpm",
                                                   "coupled_fraction",
                                                   "stuck_fraction",
                                                   "loaded_fraction",
                                                   "sliding_fraction",
                                                   "energy_balance_residual",
                                                   "absorbed_to_budal",
                                                   "z_equilibrium_m",
                                                   "budal_bound_w",
                                                   "capture_width_bound_w",
                                                   "peak_reynolds",
                                                   "steps",
                                                   "rhs_evaluations"};
  return columns;
}

std::string sweep_header(const Grid& grid) {
  std::string h;
  for (const auto& a : grid.axes) h += a.key + ",";
  for (const auto& c : sweep_summary_columns()) h += c + ",";
  h.back() = '\n';
  return h;
}

std::string sweep_row(const std::vector<double>& x, const Summary& summary, const Config& config) {
  const nlohmann::json j = summary_to_json(summary, config);
  std::string row;
  for (double v : x) row += number(v) + ",";
  for (const auto& c : sweep_summary_columns()) {
    const auto& v = j.at(c);
    row += v.is_number_float() ? number(v.get<double>()) : v.dump();
    row += ",";
  }
  row.back() = '\n';
  return row;
}

SweepReport run_sweep(const Config& base, const Grid& grid, const SweepOptions& opt) {
  namespace fs = std::filesystem;
  const auto t0 = std::chrono::steady_clock::now();
  if (grid.axes.empty()) throw ConfigError(SourceLocation{"--vary"}, "", "nothing to vary");
  if (opt.out.empty()) throw ConfigError(SourceLocation{"--out"}, "", "no output file");
  std::vector<std::string> keys;
  for (const auto& a : grid.axes) keys.push_back(a.key);
  const SimulationProblem problem(base, keys);
  const std::size_t total = grid.size();

  // Every case must be a valid configuration before anything runs.
  for (std::size_t i = 0; i < total; ++i) {
    const std::vector<double> x = grid.point(i);
    try {
      validate(problem.configure(x));
    } catch (const ConfigError& e) {
      std::string where = "--vary";
      for (std::size_t k = 0; k < keys.size(); ++k) where += fmt::format(" {}={}", keys[k], x[k]);
      throw ConfigError(SourceLocation{where}, e.key(), e.message());
    }
  }

  const std::string header = sweep_header(grid);
  std::string what = header + config_to_json(base).dump();
  for (const auto& a : grid.axes) {
    what += '\n';
    what += a.key;
    for (double v : a.values) {
      what += ',';
      what += number(v);
    }
  }
  const std::string print = fingerprint(what);
  const std::string journal = opt.out + ".partial";
  const std::string manifest_path = opt.out + ".json";
  const std::string magic = "# wavebuoy sweep journal " + print + "\n";

  SweepReport report;
  report.cases = total;
  std::map<std::size_t, std::string> rows;
  if (opt.resume) {
    if (!fs::exists(journal) && fs::exists(opt.out) && fs::exists(manifest_path)) {
      const nlohmann::json m = nlohmann::json::parse(read_file(manifest_path), nullptr, false);
      if (!m.is_discarded() && m.value("fingerprint", "") == print) {
        report.already_complete = true;
        report.manifest = m;
        return report;
      }
    }
    if (fs::exists(journal)) {
      const std::string text = read_file(journal);
      if (text.compare(0, magic.size(), magic) != 0) {
        throw ConfigError(SourceLocation{journal}, "",
                          "this journal belongs to another sweep (other grid, keys or base "
                          "configuration): delete it or run without --resume");
      }
      std::size_t pos = magic.size() + header.size();
      while (pos < text.size()) {
        const std::size_t nl = text.find('\n', pos);
        if (nl == std::string::npos) break;  // a row cut by the interruption: computed again
        const std::string line = text.substr(pos, nl + 1 - pos);
        pos = nl + 1;
        const std::size_t comma = line.find(',');
        std::size_t index = 0;
        const auto [p, ec] = std::from_chars(line.data(), line.data() + comma, index);
        if (ec != std::errc() || p != line.data() + comma || index >= total) {
          throw ConfigError(SourceLocation{journal}, "", "corrupt journal line: " + line);
        }
        rows[index] = line.substr(comma + 1);
      }
    }
  }
  // Rewrite the journal with its complete rows only, then append to it.
  {
    std::string text = magic + header;
    for (const auto& [i, r] : rows) text += std::to_string(i) + "," + r;
    write_file_atomic(journal, text);
  }
  std::FILE* jf = std::fopen(journal.c_str(), "ab");
  if (jf == nullptr) throw IoError("cannot append to '" + journal + "'");

  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < total; ++i) {
    if (!rows.count(i)) todo.push_back(i);
  }
  unsigned threads =
      opt.threads > 0 ? opt.threads : std::max(1u, std::thread::hardware_concurrency());
  threads =
      static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(1, todo.size())));

  std::mutex mu;
  std::condition_variable cv;
  std::deque<std::pair<std::size_t, std::string>> finished;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  auto worker = [&] {
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size() || stop.load()) return;
      const std::size_t index = todo[k];
      try {
        const std::vector<double> x = grid.point(index);
        const Config c = problem.configure(x);
        std::string row = sweep_row(x, simulate(c).summary, c);
        const std::lock_guard<std::mutex> lock(mu);
        finished.emplace_back(index, std::move(row));
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mu);
        if (!failure) failure = std::current_exception();
        stop = true;
      }
      cv.notify_one();
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  std::size_t computed = 0;
  bool io_failed = false;
  while (computed < todo.size()) {
    std::unique_lock<std::mutex> lock(mu);
    cv.wait(lock, [&] { return !finished.empty() || stop.load(); });
    if (finished.empty() && stop.load()) break;
    auto [index, row] = std::move(finished.front());
    finished.pop_front();
    lock.unlock();
    const std::string line = std::to_string(index) + "," + row;
    if (std::fwrite(line.data(), 1, line.size(), jf) != line.size() || std::fflush(jf) != 0) {
      io_failed = true;
      stop = true;
      break;
    }
    rows[index] = std::move(row);
    ++computed;
    if (opt.progress && !opt.progress(rows.size(), total, computed)) {
      report.interrupted = true;
      stop = true;
      break;
    }
  }
  for (auto& t : pool) t.join();
  std::fclose(jf);
  if (io_failed) throw IoError("cannot append to '" + journal + "'");
  if (failure) std::rethrow_exception(failure);
  if (report.interrupted) {
    report.computed = computed;
    return report;
  }

  std::string csv = header;
  for (const auto& [i, r] : rows) csv += r;
  write_file_atomic(opt.out, csv);
  report.computed = computed;
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json grid_json = nlohmann::json::array();
  for (const auto& a : grid.axes) {
    grid_json.push_back({{"key", a.key},
                         {"spec", a.spec},
                         {"count", a.values.size()},
                         {"first", a.values.front()},
                         {"last", a.values.back()}});
  }
  report.manifest = {{"version", version_string},
                     {"fingerprint", print},
                     {"csv", fs::path(opt.out).filename().string()},
                     {"cases", total},
                     {"computed_this_run", computed},
                     {"threads", threads},
                     {"wall_s", report.wall_s},
                     {"grid", grid_json},
                     {"base_config", config_to_json(base)}};
  {
    nlohmann::json cols = nlohmann::json::array();
    std::size_t s = 0;
    const std::string h = header.substr(0, header.size() - 1);
    for (;;) {
      const std::size_t c = h.find(',', s);
      cols.push_back(h.substr(s, c == std::string::npos ? std::string::npos : c - s));
      if (c == std::string::npos) break;
      s = c + 1;
    }
    report.manifest["columns"] = cols;
  }
  write_file_atomic(manifest_path, report.manifest.dump(2) + "\n");
  fs::remove(journal);
  return report;
}

}  // namespace wavebuoy
