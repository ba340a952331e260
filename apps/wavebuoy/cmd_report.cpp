// `wavebuoy report`: one self-contained HTML page of a run or a study, from the files the command
// wrote (docs/guide/report.md). The commands' own --report FILE call report::write_report too.
#include <memory>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "wavebuoy/report/report.hpp"

namespace wavebuoy::cli {

namespace {

struct ReportOptions {
  std::vector<std::string> inputs;
  std::string out;
  std::string title;
};

void run_report(const ReportOptions& o) {
  check_output("--out", o.out);
  std::vector<report::Document> docs;
  for (const std::string& input : o.inputs) {
    for (report::Document& d : report::read_documents(input)) docs.push_back(std::move(d));
  }
  (void)report::write_report(o.out, docs, o.title);
}

}  // namespace

void add_report_command(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  auto* sub = app.add_subcommand(
      "report",
      "Write one self-contained HTML page (interactive plots, tables, configuration; opens "
      "offline) of a run or a study from the files it wrote");
  sub->add_option("inputs", o->inputs,
                  "The outputs of one run or study: simulate --json (and its --timeseries CSV), a "
                  "sweep's CSV or manifest, matrix --json or CSV, aep --json, pareto --json, "
                  "optimize --json (and its --history CSV), or a `study paper` folder")
      ->required();
  sub->add_option("-o,--out", o->out, "The HTML file to write")->required();
  sub->add_option("--title", o->title, "The page's title (default: the command's)");
  sub->callback([o] { run_report(*o); });
}

}  // namespace wavebuoy::cli
