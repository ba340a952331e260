// The loads statistics' speed (docs/performance.md "Loads statistics"): the PCA contour of the
// 163 880-row NDBC 46022 record (issue 26's target: <= 2 s), read from its .csv.gz, and the
// rainflow DEL and a GEV short-term extreme of a 3-hour record.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "wavebuoy/io/csv_columns.hpp"
#include "wavebuoy/io/files.hpp"
#include "wavebuoy/stats/stats.hpp"

namespace {

using namespace wavebuoy;

const std::string kDir = std::string(WAVEBUOY_TEST_DATA_DIR) + "/loads/";

struct Record {
  std::vector<double> hm0, te;
};

Record read46022() {
  const std::string path = kDir + "ndbc46022_hm0_te_hourly.csv.gz";
  const auto cols = read_csv_numeric_columns(read_text_input_gz(path), path, {"Hm0", "Te"});
  Record r;
  for (std::size_t i = 0; i < cols.columns[0].size(); ++i) {
    if (cols.columns[0][i] < 20.0) {
      r.hm0.push_back(cols.columns[0][i]);
      r.te.push_back(cols.columns[1][i]);
    }
  }
  return r;
}

// Read (gunzip, parse), filter and the contour: what `wavebuoy contour --input` does.
void BM_Contour46022FromFile(benchmark::State& state) {
  for (auto _ : state) {
    const Record r = read46022();
    const stats::Contour c = stats::environmental_contour(r.hm0, r.te, {});
    benchmark::DoNotOptimize(c.hm0_m.data());
  }
}
BENCHMARK(BM_Contour46022FromFile)->Unit(benchmark::kMillisecond);

void BM_Contour46022(benchmark::State& state) {
  const Record r = read46022();
  stats::ContourOptions o;
  o.method = state.range(0) == 0 ? stats::ContourMethod::pca : stats::ContourMethod::iform;
  for (auto _ : state) {
    const stats::Contour c = stats::environmental_contour(r.hm0, r.te, o);
    benchmark::DoNotOptimize(c.hm0_m.data());
  }
  state.SetLabel(o.method == stats::ContourMethod::pca ? "pca" : "iform");
}
BENCHMARK(BM_Contour46022)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

struct Series {
  std::vector<double> t, x;
};
Series qoi() {
  const std::string path = kDir + "example_qoi.csv";
  auto cols = read_csv_numeric_columns(read_text_input(path), path, {"t_s", "qoi"});
  return {std::move(cols.columns[0]), std::move(cols.columns[1])};
}

void BM_DamageEquivalentLoad3h(benchmark::State& state) {
  const Series s = qoi();
  for (auto _ : state) {
    benchmark::DoNotOptimize(stats::damage_equivalent_load(s.x, 4.0, 100, 10800.0));
  }
}
BENCHMARK(BM_DamageEquivalentLoad3h)->Unit(benchmark::kMillisecond);

void BM_ShortTermExtreme3h(benchmark::State& state) {
  const Series s = qoi();
  const auto method = static_cast<stats::ExtremeMethod>(state.range(0));
  for (auto _ : state) {
    const auto d = stats::short_term_extreme(s.t, s.x, method, 600.0);
    benchmark::DoNotOptimize(d.most_probable_maximum());
  }
  state.SetLabel(std::string(stats::method_name(method)));
}
BENCHMARK(BM_ShortTermExtreme3h)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
