// One step of the online state estimator (observe y, commit u) of a 6-state,
// 2-input, 11-output model (the goal's size): the per-step cost every robot
// pays once per model during learning. Results in docs/sysid.md.
#include <benchmark/benchmark.h>

#include "cvarl/sysid/estimator.h"
#include "cvarl/sysid/random_system.h"

namespace {

void BM_EstimatorStep(benchmark::State& state) {
  const int q = static_cast<int>(state.range(0));
  const auto model = cvarl::sysid::random_system(6, 2, q, 91);
  const auto data = cvarl::sysid::simulate(model, 1, 4096, 92);
  const auto& ep = data.episodes.front();
  cvarl::sysid::OnlineEstimator est(model);
  Eigen::VectorXd y(q), u(2);
  long t = 0;
  for (auto _ : state) {
    y = ep.y.row(t).transpose();
    u = ep.u.row(t).transpose();
    benchmark::DoNotOptimize(est.observe(y).data());
    est.commit(u);
    if (++t == ep.y.rows()) {
      t = 0;
      est.reset();
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EstimatorStep)->Arg(4)->Arg(11);

}  // namespace
