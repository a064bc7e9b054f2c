// Learning quality of each quantiser on a toy continuous task (counters,
// not timings): a point robot must reach a disc around the origin; it sees
// a correlated, skewed transform of its position plus an irrelevant axis,
// like an unnormalised estimated state. Q-learning on each quantisation with
// the same budget; the counters are the greedy policy's success rate and
// mean steps over 500 evaluation trials.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "cvarl/core/random.h"
#include "cvarl/learn/tabular_agent.h"

namespace cvarl::learn {
namespace {

double gauss(std::mt19937_64& rng) {
  double u1 = 1.0 - uniform01(rng), u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

struct PointTask {
  double px = 0.0, py = 0.0;
  void reset(std::mt19937_64& rng) {
    do {
      px = 2.0 * uniform01(rng) - 1.0;
      py = 2.0 * uniform01(rng) - 1.0;
    } while (px * px + py * py < 0.16);
  }
  // Observed state: correlated, skewed, plus a noise axis.
  std::array<double, 3> observe(std::mt19937_64& rng) const {
    return {3.0 * (px + 0.5 * py), std::exp(2.5 * py) - 1.0, 0.3 * gauss(rng)};
  }
  // Action 0 stays; 1..6 move 0.1 towards 60-degree headings.
  bool step(int a, std::mt19937_64& rng) {
    if (a > 0) {
      double th = (a - 1) * std::numbers::pi / 3.0;
      px += 0.1 * std::cos(th) + 0.01 * gauss(rng);
      py += 0.1 * std::sin(th) + 0.01 * gauss(rng);
    }
    px = std::clamp(px, -1.2, 1.2);
    py = std::clamp(py, -1.2, 1.2);
    return px * px + py * py < 0.0625;
  }
};

void BM_QuantiserLearningQuality(benchmark::State& state) {
  const auto method = static_cast<QuantiserOptions::Method>(state.range(0));
  const int kTrain = 3000, kEval = 500, kMaxSteps = 80;
  double success = 0.0, avg_steps = 0.0;
  for (auto _ : state) {
    std::mt19937_64 rng(21);
    // Samples for fitting from random walks.
    Eigen::MatrixXd samples(8000, 3);
    PointTask w;
    for (int i = 0; i < 8000; ++i) {
      if (i % 40 == 0) w.reset(rng);
      auto x = w.observe(rng);
      for (int j = 0; j < 3; ++j) samples(i, j) = x[static_cast<size_t>(j)];
      w.step(uniform_int(rng, kNumActions), rng);
    }
    QuantiserOptions qo;
    qo.method = method;
    qo.num_axes = 2;
    qo.bins = static_cast<int>(state.range(1));  // bins^2 cells for the grids
    qo.clusters = qo.bins * qo.bins;             // as many for k-means
    TabularAgent agent(Quantiser::fit(samples, qo, rng));
    Explorer explorer(ExplorerOptions::epsilon_greedy(0.5, 0.05, 0.999));
    for (int ep = 0; ep < kTrain; ++ep) {
      w.reset(rng);
      auto x = w.observe(rng);
      for (int t = 0; t < kMaxSteps; ++t) {
        int a = agent.act(x.data(), explorer, rng);
        bool done = w.step(a, rng);
        auto x2 = w.observe(rng);
        agent.update(x.data(), a, done ? 1.0 : 0.0, x2.data(), end_of(done, t == kMaxSteps - 1));
        if (done) break;
        x = x2;
      }
      explorer.end_episode();
    }
    int wins = 0;
    long long total_steps = 0;
    for (int ep = 0; ep < kEval; ++ep) {
      w.reset(rng);
      int t = 0;
      for (; t < kMaxSteps; ++t) {
        auto x = w.observe(rng);
        if (w.step(agent.act_greedy(x.data()), rng)) {
          ++wins;
          break;
        }
      }
      total_steps += t + 1;
    }
    success = static_cast<double>(wins) / kEval;
    avg_steps = static_cast<double>(total_steps) / kEval;
  }
  state.counters["success"] = success;
  state.counters["avg_steps"] = avg_steps;
}
BENCHMARK(BM_QuantiserLearningQuality)
    ->ArgNames({"method", "bins"})
    ->ArgsProduct({{0, 1, 2}, {5, 10}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cvarl::learn
