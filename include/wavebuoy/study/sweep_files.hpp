// The files of a sweep, one sink: the journal of finished rows (so that an interrupted sweep
// resumes), then the CSV and the manifest, written atomically at the end. A fingerprint of the
// grid, the base configuration and the columns ties the journal and the manifest to one sweep.
#pragma once

#include <cstddef>
#include <cstdio>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/io/files.hpp"
#include "wavebuoy/study/sweep.hpp"

namespace wavebuoy {

// What ties files to a sweep: a hash of its columns, base configuration and grid values.
// With a CaseEvaluator: its columns and identity too.
std::string sweep_fingerprint(const Grid& grid, const Config& base,
                              const CaseEvaluator* evaluator = nullptr);

class SweepFiles {
 public:
  // `out` is the CSV; the journal is out + ".partial", the manifest out + ".json".
  SweepFiles(std::string out, const Grid& grid, const Config& base,
             const CaseEvaluator* evaluator = nullptr);
  ~SweepFiles();
  SweepFiles(const SweepFiles&) = delete;
  SweepFiles& operator=(const SweepFiles&) = delete;

  [[nodiscard]] const std::string& fingerprint() const { return print_; }
  [[nodiscard]] const std::string& csv_path() const { return out_; }
  [[nodiscard]] const std::string& journal_path() const { return journal_; }
  [[nodiscard]] const std::string& manifest_path() const { return manifest_path_; }

  // What a resume found.
  struct Resumed {
    bool complete = false;    // the finished sweep's CSV and manifest (the table holds the CSV)
    nlohmann::json manifest;  // of a complete sweep
    std::vector<bool> done;   // per row: in the table already (from the journal or the CSV)
  };
  // Starts the sink: first takes the lock of `out` (OutputLock, "<out>.lock", held until the
  // sink is destroyed: a second process writing the same `out` gets an IoError naming the
  // holder's pid) and removes every other process's temporaries of the three files. With `resume`:
  // a finished sweep's CSV is loaded into `table` (complete), or the journal's rows are; the
  // journal is then rewritten with its complete rows only (a row cut by an interruption is computed
  // again). Without: a fresh journal. Throws ConfigError for a journal or CSV of another sweep or
  // with a corrupt line (file:line), IoError for files.
  Resumed open(bool resume, SweepTable& table);
  // A finished row (the varied keys' values, then the summary columns) into the journal.
  void append(std::size_t index, std::span<const double> row);
  // The journal's rows so far are on disk.
  void flush();
  // The CSV and the manifest, atomically; the journal is removed.
  void finish(const SweepTable& table, const nlohmann::json& manifest);

 private:
  void close();
  std::string out_, journal_, manifest_path_;
  std::string header_, print_, magic_;
  Grid grid_;
  std::FILE* jf_ = nullptr;
  std::optional<OutputLock> lock_;
};

}  // namespace wavebuoy
