// identify() with default options, in process, on the systems of set 1 of
// the benchmark class (class_system: n 2-8, m 1-3, q 1-5, N = 3000 or 20000;
// the training records of tests/sysid/class_systems_test.cc): the part of
// `cvarl identify`'s time that is identification, without start-up and CSV
// reading (bench/sysid/class_speed.sh times the whole process). Results in
// docs/sysid.md, "Speed".
#include <benchmark/benchmark.h>

#include <cstdint>
#include <map>
#include <string>

#include "cvarl/sysid/cva.h"
#include "cvarl/sysid/random_system.h"

namespace {

using cvarl::sysid::Dataset;

constexpr int kSet = 1;

struct Record {
  cvarl::sysid::ClassSystem system;
  Dataset data;
};

// System i of set 1 and its training record, as the class test draws them.
const Record& record_of(int i) {
  static std::map<int, Record> cache;
  auto it = cache.find(i);
  if (it == cache.end()) {
    const std::uint64_t seed = cvarl::sysid::class_seed(kSet, i);
    Record r;
    r.system = cvarl::sysid::class_system(seed);
    r.data = cvarl::sysid::class_training_record(r.system, seed);
    it = cache.emplace(i, std::move(r)).first;
  }
  return it->second;
}

void BM_IdentifyClassSystem(benchmark::State& state) {
  const Record& r = record_of(static_cast<int>(state.range(0)));
  const cvarl::sysid::Model& s = r.system.system;
  cvarl::sysid::IdentifyResult result;
  for (auto _ : state) {
    result = cvarl::sysid::identify(r.data, cvarl::sysid::IdentifyOptions{});
    benchmark::DoNotOptimize(result.model.A.data());
  }
  state.SetLabel("n=" + std::to_string(s.n) + " m=" + std::to_string(s.m) +
                 " q=" + std::to_string(s.q) + " N=" + std::to_string(r.system.rows));
  state.counters["l"] = result.model.l;
  state.counters["n_hat"] = result.model.n;
  state.counters["max_lag"] = result.max_lag;
  state.SetItemsProcessed(state.iterations() * r.system.rows);
}
BENCHMARK(BM_IdentifyClassSystem)->DenseRange(0, 11)->Unit(benchmark::kMillisecond);

}  // namespace
