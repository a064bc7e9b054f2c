// Cost of the learning step (quantise + choose + update) for a plain tabular
// agent and for the modular agent, the cost of one quantiser lookup per
// method, and the occupancy of each quantiser on CVA-like data (counters).
//
//   build-learn/bin/bench_learn
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "cvarl/core/random.h"
#include "cvarl/learn/modular_agent.h"
#include "cvarl/learn/tabular_agent.h"

namespace cvarl::learn {
namespace {

double normal(std::mt19937_64& rng) {
  double u1 = 1.0 - uniform01(rng), u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// CVA-like states: correlated, zero-mean, variances decreasing along the
// axes (as canonical variates ordered by correlation), one skewed axis.
Eigen::MatrixXd cva_like(int n, int d, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Eigen::MatrixXd mix = Eigen::MatrixXd::Identity(d, d);
  for (int i = 0; i < d; ++i) {
    for (int j = 0; j < i; ++j) mix(i, j) = 0.4 * normal(rng);
    mix.row(i) *= std::pow(0.7, i);
  }
  Eigen::MatrixXd x(n, d);
  for (int r = 0; r < n; ++r) {
    Eigen::VectorXd z(d);
    for (int i = 0; i < d; ++i) z(i) = normal(rng);
    x.row(r) = (mix * z).transpose();
    x(r, d - 1) = std::exp(x(r, d - 1)) - 1.0;
  }
  return x;
}

Quantiser make_quantiser(const Eigen::MatrixXd& x, QuantiserOptions::Method m, int cells) {
  QuantiserOptions o;
  o.method = m;
  if (m == QuantiserOptions::Method::kKMeans) {
    o.clusters = cells;
    o.num_axes = static_cast<int>(x.cols());
  } else if (cells == 64) {
    o.bins_per_axis = {4, 4, 2, 2};  // 64 cells on the 4 leading axes
  } else {
    o.bins_per_axis = {5, 4, 4, 3, 2, 2};  // 960 cells
  }
  std::mt19937_64 rng(1);
  return Quantiser::fit(x, o, rng);
}

void BM_TabularStep(benchmark::State& state) {
  const int d = 10;
  Eigen::MatrixXd xs = cva_like(4096, d, 2);
  Eigen::MatrixXd rows = xs.transpose();  // column-major: each state contiguous
  TabularAgent agent(make_quantiser(xs, QuantiserOptions::Method::kEqualFrequency, 960));
  Explorer explorer(ExplorerOptions::semi_uniform(0.2));
  std::mt19937_64 rng(3);
  int i = 0;
  for (auto _ : state) {
    const double* x = rows.col(i).data();
    const double* x2 = rows.col((i + 1) & 4095).data();
    int a = agent.act(x, explorer, rng);
    double td = agent.update(x, a, (i & 255) == 0 ? 1.0 : 0.0, x2,
                             (i & 255) == 0 ? StepEnd::kTerminated : StepEnd::kContinue);
    benchmark::DoNotOptimize(td);
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TabularStep);

void BM_ModularStep(benchmark::State& state) {
  const int d = 11;  // ball 4 + goal 2 (task), other robot 5 (collision)
  Eigen::MatrixXd xs = cva_like(4096, d, 4);
  Eigen::MatrixXd rows = xs.transpose();
  std::vector<int> task_dims = {0, 1, 2, 3, 4, 5}, avoid_dims = {6, 7, 8, 9, 10};
  std::vector<Module> mods;
  mods.push_back(Module::make("task", task_dims,
                              make_quantiser(gather_columns(xs, task_dims),
                                             QuantiserOptions::Method::kEqualFrequency, 960)));
  mods.push_back(Module::make("avoid", avoid_dims,
                              make_quantiser(gather_columns(xs, avoid_dims),
                                             QuantiserOptions::Method::kEqualFrequency, 64)));
  std::mt19937_64 rng(5);
  for (Module& m : mods) {  // learned-looking tables: some agreement, some conflict
    for (int s = 0; s < m.q.num_states(); ++s) {
      for (int a = 0; a < m.q.num_actions(); ++a) m.q.set(s, a, 0.3 * uniform01(rng));
    }
  }
  ModularAgent agent(std::move(mods));
  Explorer explorer(ExplorerOptions::semi_uniform(0.2));
  int i = 0;
  for (auto _ : state) {
    const double* x = rows.col(i).data();
    const double* x2 = rows.col((i + 1) & 4095).data();
    Decision dec = agent.decide(x, explorer, rng);
    double td = agent.update_relearn(x, dec.action, -0.01, x2, StepEnd::kContinue);
    benchmark::DoNotOptimize(td);
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["relearn_states"] = static_cast<double>(agent.num_relearn_states());
  AreaCounts c = agent.count_areas(xs);
  state.counters["relearn_share"] = static_cast<double>(c.relearn) / c.total;
}
BENCHMARK(BM_ModularStep);

// The same loop as a trainer would write it: the next state's cells are
// computed once and carried over.
void BM_ModularStepCells(benchmark::State& state) {
  const int d = 11;
  Eigen::MatrixXd xs = cva_like(4096, d, 4);
  Eigen::MatrixXd rows = xs.transpose();
  std::vector<int> task_dims = {0, 1, 2, 3, 4, 5}, avoid_dims = {6, 7, 8, 9, 10};
  std::vector<Module> mods;
  mods.push_back(Module::make("task", task_dims,
                              make_quantiser(gather_columns(xs, task_dims),
                                             QuantiserOptions::Method::kEqualFrequency, 960)));
  mods.push_back(Module::make("avoid", avoid_dims,
                              make_quantiser(gather_columns(xs, avoid_dims),
                                             QuantiserOptions::Method::kEqualFrequency, 64)));
  std::mt19937_64 rng(5);
  for (Module& m : mods) {
    for (int s = 0; s < m.q.num_states(); ++s) {
      for (int a = 0; a < m.q.num_actions(); ++a) m.q.set(s, a, 0.3 * uniform01(rng));
    }
  }
  ModularAgent agent(std::move(mods));
  Explorer explorer(ExplorerOptions::semi_uniform(0.2));
  int c[2], c2[2];
  agent.cells(rows.col(0).data(), c);
  int i = 0;
  for (auto _ : state) {
    i = (i + 1) & 4095;
    agent.cells(rows.col(i).data(), c2);
    Decision dec = agent.decide_cells(c, explorer, rng);
    double td = agent.update_relearn_cells(c, dec.action, -0.01, c2, StepEnd::kContinue);
    benchmark::DoNotOptimize(td);
    c[0] = c2[0];
    c[1] = c2[1];
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ModularStepCells);

// One lookup, and the occupancy of the cells on fresh data:
//   empty_share  share of cells no fresh sample falls in,
//   entropy      occupancy entropy / log(cells) (1 = perfectly balanced),
//   distortion   mean squared distance to the cell mean, z-scored units.
void BM_QuantiserCell(benchmark::State& state) {
  const auto m = static_cast<QuantiserOptions::Method>(state.range(0));
  const int cells = static_cast<int>(state.range(1));
  const int d = 8;
  Eigen::MatrixXd fit = cva_like(20000, d, 6);
  Eigen::MatrixXd fresh = cva_like(20000, d, 7);
  Quantiser q = make_quantiser(fit, m, cells);
  Eigen::MatrixXd rows = fresh.transpose();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.cell(rows.col(i).data()));
    i = (i + 1) % 20000;
  }
  state.SetItemsProcessed(state.iterations());
  // Occupancy on the fresh data.
  Eigen::RowVectorXd mean = fresh.colwise().mean();
  Eigen::RowVectorXd sd = ((fresh.rowwise() - mean).colwise().squaredNorm() / 20000.0).cwiseSqrt();
  Eigen::MatrixXd z = (fresh.rowwise() - mean).array().rowwise() / sd.array();
  const int n = q.num_cells();
  std::vector<int> count(static_cast<size_t>(n), 0);
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(n, d);
  std::vector<int> cell(20000);
  for (int r = 0; r < 20000; ++r) {
    cell[static_cast<size_t>(r)] = q.cell(rows.col(r).data());
    ++count[static_cast<size_t>(cell[static_cast<size_t>(r)])];
    sum.row(cell[static_cast<size_t>(r)]) += z.row(r);
  }
  double h = 0.0, empty = 0.0, dist = 0.0;
  for (int c = 0; c < n; ++c) {
    if (count[static_cast<size_t>(c)] == 0) {
      empty += 1.0;
      continue;
    }
    double p = count[static_cast<size_t>(c)] / 20000.0;
    h -= p * std::log(p);
    sum.row(c) /= count[static_cast<size_t>(c)];
  }
  for (int r = 0; r < 20000; ++r)
    dist += (z.row(r) - sum.row(cell[static_cast<size_t>(r)])).squaredNorm();
  state.counters["cells"] = n;
  state.counters["empty_share"] = empty / n;
  state.counters["entropy"] = h / std::log(static_cast<double>(n));
  state.counters["distortion"] = dist / 20000.0;
}
BENCHMARK(BM_QuantiserCell)
    ->ArgNames({"method", "cells"})
    ->Args({0, 64})
    ->Args({1, 64})
    ->Args({2, 64})
    ->Args({0, 960})
    ->Args({1, 960})
    ->Args({2, 256});

}  // namespace
}  // namespace cvarl::learn
