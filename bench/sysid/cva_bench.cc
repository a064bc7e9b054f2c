// The scan method (IdentifyMethod::kScan: l = 1..10, every n, AIC, stability
// of every candidate) on a random 2-input, 11-output system (the size of
// the goal features), and the window-covariance pass alone. The default
// method on the benchmark class is in class_bench.cc.
#include <benchmark/benchmark.h>

#include <map>

#include "cvarl/sysid/cva.h"
#include "cvarl/sysid/random_system.h"
#include "sysid/window_covariance.h"

namespace {

using cvarl::sysid::Dataset;

const Dataset& data_of(long rows) {
  static std::map<long, Dataset> cache;
  auto it = cache.find(rows);
  if (it == cache.end()) {
    const auto truth = cvarl::sysid::random_system(6, 2, 11, 77);
    it = cache.emplace(rows, cvarl::sysid::simulate(truth, 1, rows, 78)).first;
  }
  return it->second;
}

void BM_IdentifyScan(benchmark::State& state) {
  const Dataset& data = data_of(state.range(0));
  cvarl::sysid::IdentifyOptions opt;
  opt.method = cvarl::sysid::IdentifyMethod::kScan;
  opt.max_lag = 10;
  int n = 0;
  for (auto _ : state) {
    auto r = cvarl::sysid::identify(data, opt);
    n = r.model.n;
    benchmark::DoNotOptimize(r);
  }
  state.counters["n"] = n;
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_IdentifyScan)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

void BM_WindowCovariance(benchmark::State& state) {
  const Dataset& data = data_of(state.range(0));
  const auto scaling = cvarl::sysid::internal::channel_scaling(data);
  for (auto _ : state) {
    auto wc = cvarl::sysid::internal::window_covariance(data, scaling, 10);
    benchmark::DoNotOptimize(wc.S.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_WindowCovariance)
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond);

}  // namespace
