// Grid sweeps: parsing, the problem type, parallel evaluation, the resumable journal.
#include "wavebuoy/study/sweep.hpp"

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
#include "wavebuoy/io/io.hpp"
#include "wavebuoy/run/batch.hpp"
#include "wavebuoy/version.hpp"

namespace wavebuoy {

namespace {

double parse_value(std::string_view text, const SourceLocation& where, const std::string& key) {
  const std::string expected = key + "=LO:HI:STEP or " + key + "=v1,v2,...";
  return parse_spec_number(text, where, key, expected.c_str());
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
    const std::vector<std::string_view> parts = split_spec(rest, ':');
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
    for (const std::string_view v : split_spec(rest, ',')) {
      axis.values.push_back(parse_value(v, where, axis.key));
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

const std::vector<std::string>& sweep_summary_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c;
    for (const auto& o : summary_outputs()) c.emplace_back(o.name);
    return c;
  }();
  return columns;
}

std::string sweep_header(const Grid& grid) {
  std::string h;
  for (const auto& a : grid.axes) h += a.key + ",";
  for (const auto& c : sweep_summary_columns()) h += c + ",";
  h.back() = '\n';
  return h;
}

std::string sweep_row(const std::vector<double>& x, const Summary& summary) {
  std::string row;
  for (double v : x) row += number(v) + ",";
  for (const auto& o : summary_outputs()) {
    row += number(o.get(summary));
    row += ",";
  }
  row.back() = '\n';
  return row;
}

namespace {

// The root's side of a sweep's files: the journal of finished rows (resume), and the fingerprint
// that ties a journal and a manifest to one grid, base configuration and column set.
struct SweepFiles {
  std::string header, print, journal, manifest_path, magic;
};

// Resume: the rows already in the journal (or `complete` if a finished sweep's CSV and manifest
// are there); then rewrites the journal with its complete rows only.
std::map<std::size_t, std::string> load_journal(const SweepFiles& f, const SweepOptions& opt,
                                                std::size_t total, SweepReport& report) {
  namespace fs = std::filesystem;
  std::map<std::size_t, std::string> rows;
  if (opt.resume) {
    if (!fs::exists(f.journal) && fs::exists(opt.out) && fs::exists(f.manifest_path)) {
      const nlohmann::json m = nlohmann::json::parse(read_file(f.manifest_path), nullptr, false);
      if (!m.is_discarded() && m.value("fingerprint", "") == f.print) {
        report.already_complete = true;
        report.manifest = m;
        return rows;
      }
    }
    if (fs::exists(f.journal)) {
      const std::string text = read_file(f.journal);
      if (text.compare(0, f.magic.size(), f.magic) != 0) {
        throw ConfigError(SourceLocation{f.journal}, "",
                          "this journal belongs to another sweep (other grid, keys or base "
                          "configuration): delete it or run without --resume");
      }
      std::size_t pos = f.magic.size() + f.header.size();
      while (pos < text.size()) {
        const std::size_t nl = text.find('\n', pos);
        if (nl == std::string::npos) break;  // a row cut by the interruption: computed again
        const std::string line = text.substr(pos, nl + 1 - pos);
        pos = nl + 1;
        const std::size_t comma = line.find(',');
        std::size_t index = 0;
        const auto [p, ec] = std::from_chars(line.data(), line.data() + comma, index);
        if (ec != std::errc() || p != line.data() + comma || index >= total) {
          throw ConfigError(SourceLocation{f.journal}, "", "corrupt journal line: " + line);
        }
        rows[index] = line.substr(comma + 1);
      }
    }
  }
  std::string text = f.magic + f.header;
  for (const auto& [i, r] : rows) text += std::to_string(i) + "," + r;
  write_file_atomic(f.journal, text);
  return rows;
}

[[noreturn]] void rethrow_remote(int kind, const std::string& message) {
  switch (static_cast<SweepFailure>(kind)) {
    case SweepFailure::config:
      throw ConfigError(SourceLocation{}, "", message);
    case SweepFailure::numerical:
      throw NumericalError(0.0, message);
    case SweepFailure::io:
      throw IoError(message);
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
  } catch (const std::exception& x) {
    return {static_cast<int>(SweepFailure::other), x.what()};
  } catch (...) {
    return {static_cast<int>(SweepFailure::other), "unknown error"};
  }
}

}  // namespace

SweepReport run_sweep(const Config& base, const Grid& grid, const SweepOptions& opt) {
  namespace fs = std::filesystem;
  const auto t0 = std::chrono::steady_clock::now();
  if (grid.axes.empty()) throw ConfigError(SourceLocation{"--vary"}, "", "nothing to vary");
  if (opt.out.empty()) throw ConfigError(SourceLocation{"--out"}, "", "no output file");
  SweepTransport* net = opt.transport;
  const int rank = net ? net->rank() : 0;
  const int ranks = net ? net->size() : 1;
  const bool root = rank == 0;
  std::vector<std::string> keys;
  for (const auto& a : grid.axes) keys.push_back(a.key);
  const SimulationProblem problem(base, keys);
  const std::size_t total = grid.size();

  // Every case must be a valid configuration before anything runs (on every rank alike).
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

  SweepFiles files;
  files.header = sweep_header(grid);
  {
    std::string what = files.header + config_to_json(base).dump();
    for (const auto& a : grid.axes) {
      what += '\n';
      what += a.key;
      for (double v : a.values) {
        what += ',';
        what += number(v);
      }
    }
    files.print = fingerprint(what);
  }
  files.journal = opt.out + ".partial";
  files.manifest_path = opt.out + ".json";
  files.magic = "# wavebuoy sweep journal " + files.print + "\n";

  SweepReport report;
  report.cases = total;
  report.root = root;
  std::map<std::size_t, std::string> rows;
  std::vector<std::size_t> todo;
  if (root) {
    try {
      rows = load_journal(files, opt, total, report);
    } catch (...) {
      if (net) {
        bool ok = false;
        net->broadcast(todo, ok);
      }
      throw;
    }
    if (!report.already_complete) {
      for (std::size_t i = 0; i < total; ++i) {
        if (!rows.count(i)) todo.push_back(i);
      }
    }
  }
  if (net) {
    bool ok = true;
    net->broadcast(todo, ok);
    if (!ok) throw std::runtime_error("the root rank failed before the sweep started");
  }
  // This rank's share: every ranks-th case still to do.
  std::vector<std::size_t> mine;
  for (std::size_t k = static_cast<std::size_t>(rank); k < todo.size();
       k += static_cast<std::size_t>(ranks)) {
    mine.push_back(todo[k]);
  }
  const int local = net ? std::max(1, net->local_size()) : 1;
  unsigned threads = opt.threads;
  if (threads == 0) {
    threads = std::max(1u, std::thread::hardware_concurrency() / static_cast<unsigned>(local));
  }
  threads =
      static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(1, mine.size())));

  std::FILE* jf = nullptr;
  if (root && !report.already_complete) {
    jf = std::fopen(files.journal.c_str(), "ab");
    if (jf == nullptr) throw IoError("cannot append to '" + files.journal + "'");
  }

  std::mutex mu;
  std::condition_variable cv;
  std::deque<std::pair<std::size_t, std::string>> finished;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  // Cases are taken four at a time: the fixed-step ones run as one SIMD batch (batch.hpp), with
  // the same results as one at a time.
  constexpr std::size_t chunk = 4;
  auto worker = [&] {
    std::vector<Config> configs;
    std::vector<std::vector<double>> points;
    for (;;) {
      const std::size_t k = next.fetch_add(chunk);
      if (k >= mine.size() || stop.load()) return;
      try {
        configs.clear();
        points.clear();
        for (std::size_t j = k; j < std::min(k + chunk, mine.size()); ++j) {
          points.push_back(grid.point(mine[j]));
          configs.push_back(problem.configure(points.back()));
        }
        const std::vector<Summary> summaries = simulate_summaries(configs);
        std::vector<std::pair<std::size_t, std::string>> rows_done;
        for (std::size_t j = 0; j < configs.size(); ++j) {
          rows_done.emplace_back(mine[k + j], sweep_row(points[j], summaries[j]));
        }
        const std::lock_guard<std::mutex> lock(mu);
        for (auto& r : rows_done) finished.push_back(std::move(r));
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mu);
        if (!failure) failure = std::current_exception();
        stop = true;
      }
      cv.notify_one();
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads && !mine.empty(); ++t) pool.emplace_back(worker);

  std::size_t computed = 0;    // rows finished this run (all ranks, on the root)
  std::size_t local_done = 0;  // this rank's rows
  int ranks_done = 1;          // the root counts itself; others report `done`
  bool io_failed = false;
  std::exception_ptr remote;
  const auto tick = std::chrono::milliseconds(net ? 2 : 200);
  // Rows go to the journal as they arrive; it is flushed once per batch (below), so a row is
  // "finished" once it is in the journal: an interruption recomputes at most the last batch.
  auto take_row = [&](std::size_t index, std::string row) {
    const std::string line = std::to_string(index) + "," + row;
    if (std::fwrite(line.data(), 1, line.size(), jf) != line.size()) {
      io_failed = true;
      stop = true;
      return false;
    }
    rows[index] = std::move(row);
    ++computed;
    if (opt.progress && !opt.progress(rows.size(), total, computed)) {
      report.interrupted = true;
      stop = true;
      return false;
    }
    return true;
  };
  for (;;) {
    // This rank's finished rows.
    std::deque<std::pair<std::size_t, std::string>> batch;
    {
      std::unique_lock<std::mutex> lock(mu);
      cv.wait_for(lock, tick, [&] { return !finished.empty() || stop.load(); });
      batch.swap(finished);
    }
    bool go = true;
    for (auto& [index, row] : batch) {
      ++local_done;
      if (root) {
        if (!take_row(index, std::move(row))) {
          go = false;
          break;
        }
      } else {
        net->send_row(index, row);
      }
    }
    if (!go) break;
    // The other ranks' rows.
    if (root && net) {
      for (;;) {
        SweepTransport::Message m = net->poll();
        if (m.type == SweepTransport::Message::Type::none) break;
        if (m.type == SweepTransport::Message::Type::row) {
          if (!take_row(m.index, std::move(m.text))) {
            go = false;
            break;
          }
        } else if (m.type == SweepTransport::Message::Type::done) {
          ++ranks_done;
        } else {
          try {
            rethrow_remote(m.kind, m.text);
          } catch (...) {
            remote = std::current_exception();
          }
          stop = true;
          go = false;
          break;
        }
      }
    }
    if (root && jf != nullptr && std::fflush(jf) != 0) {
      io_failed = true;
      stop = true;
      go = false;
    }
    if (!go) break;
    bool local_failed = false;
    {
      const std::lock_guard<std::mutex> lock(mu);
      local_failed = failure != nullptr;
    }
    if (local_failed) break;
    const bool local_finished = local_done == mine.size();
    if (root ? (local_finished && ranks_done == ranks && computed == todo.size())
             : local_finished) {
      break;
    }
  }
  for (auto& t : pool) t.join();
  if (jf != nullptr) std::fclose(jf);
  if (!root) {
    if (failure) {
      const auto [kind, message] = classify(failure);
      net->send_failure(kind, message);
      std::rethrow_exception(failure);
    }
    net->send_done();
    report.computed = local_done;
    report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return report;
  }
  if (io_failed) throw IoError("cannot append to '" + files.journal + "'");
  if (failure) std::rethrow_exception(failure);
  if (remote) std::rethrow_exception(remote);
  if (report.already_complete) return report;
  if (report.interrupted) {
    report.computed = computed;
    return report;
  }

  std::string csv = files.header;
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
                     {"fingerprint", files.print},
                     {"csv", fs::path(opt.out).filename().string()},
                     {"cases", total},
                     {"computed_this_run", computed},
                     {"threads", threads},
                     {"ranks", ranks},
                     {"wall_s", report.wall_s},
                     {"grid", grid_json},
                     {"base_config", config_to_json(base)}};
  {
    nlohmann::json cols = nlohmann::json::array();
    std::size_t s = 0;
    const std::string h = files.header.substr(0, files.header.size() - 1);
    for (;;) {
      const std::size_t c = h.find(',', s);
      cols.push_back(h.substr(s, c == std::string::npos ? std::string::npos : c - s));
      if (c == std::string::npos) break;
      s = c + 1;
    }
    report.manifest["columns"] = cols;
  }
  write_file_atomic(files.manifest_path, report.manifest.dump(2) + "\n");
  fs::remove(files.journal);
  return report;
}

}  // namespace wavebuoy
