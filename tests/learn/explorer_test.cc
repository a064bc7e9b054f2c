// Explorer: the semi-uniform rule explores at rate p, random actions are
// uniform, greedy ties are broken by chance or by index, epsilon decays, and
// the same seed gives the same choices.
#include "cvarl/learn/explorer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cvarl/core/error.h"
#include "cvarl/learn/q_table.h"

namespace cvarl::learn {
namespace {

// FNV-1a of 1000 semi-uniform choices (p = 0.3) from seed 5; see the last test.
constexpr std::uint64_t kPinnedHash = 7129958219647000357ull;

QTable table_with_greedy(int greedy) {
  QTable q(1);
  for (int a = 0; a < kNumActions; ++a) q.set(0, a, 0.1 * a);
  q.set(0, greedy, 5.0);
  return q;
}

// |count - n p| < 5 sqrt(n p (1 - p)).
void expect_binomial(int count, int n, double p, const char* what) {
  EXPECT_LT(std::abs(count - n * p), 5.0 * std::sqrt(n * p * (1.0 - p)))
      << what << ": " << count << " of " << n << ", expected p = " << p;
}

TEST(Explorer, SemiUniformExploresAtRateP) {
  const double p = 0.2;
  const int n = 100000;
  Explorer ex(ExplorerOptions::semi_uniform(p));
  QTable q = table_with_greedy(4);
  std::mt19937_64 rng(42);
  int explored = 0, non_greedy = 0;
  std::vector<int> random_action(kNumActions, 0);
  for (int i = 0; i < n; ++i) {
    bool e = false;
    int a = ex.choose(q.row(0), kNumActions, rng, &e);
    explored += e;
    non_greedy += a != 4;
    if (e) ++random_action[static_cast<size_t>(a)];
    if (!e) {
      ASSERT_EQ(a, 4);
    }
  }
  expect_binomial(explored, n, p, "explored");
  // The random action may be the greedy one: non-greedy rate p (A-1)/A.
  expect_binomial(non_greedy, n, p * (kNumActions - 1) / kNumActions, "non-greedy");
  for (int a = 0; a < kNumActions; ++a) {
    expect_binomial(random_action[static_cast<size_t>(a)], explored, 1.0 / kNumActions,
                    "random action");
  }
  EXPECT_EQ(ex.epsilon(), p);
  ex.end_episode();
  EXPECT_EQ(ex.epsilon(), p);  // fixed probability
}

TEST(Explorer, GreedyNeverExplores) {
  Explorer ex(ExplorerOptions::greedy());
  QTable q = table_with_greedy(6);
  std::mt19937_64 rng(1);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(ex.choose(q, 0, rng), 6);
}

TEST(Explorer, TiesAreBrokenByChanceOrByIndex) {
  QTable q(1);
  q.set(0, 1, 1.0);
  q.set(0, 3, 1.0);
  q.set(0, 5, 1.0);
  std::mt19937_64 rng(3);
  Explorer chance(ExplorerOptions::greedy());
  std::vector<int> count(kNumActions, 0);
  const int n = 30000;
  for (int i = 0; i < n; ++i) ++count[static_cast<size_t>(chance.choose(q, 0, rng))];
  for (int a : {0, 2, 4, 6}) EXPECT_EQ(count[static_cast<size_t>(a)], 0);
  for (int a : {1, 3, 5}) expect_binomial(count[static_cast<size_t>(a)], n, 1.0 / 3, "tie");
  ExplorerOptions o = ExplorerOptions::greedy();
  o.random_ties = false;
  Explorer index(o);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(index.choose(q, 0, rng), 1);
}

TEST(Explorer, EpsilonDecaysPerEpisodeToItsFloor) {
  Explorer ex(ExplorerOptions::epsilon_greedy(0.5, 0.05, 0.9));
  EXPECT_EQ(ex.epsilon(), 0.5);
  ex.end_episode();
  EXPECT_DOUBLE_EQ(ex.epsilon(), 0.45);
  ex.set_episode(1000);
  EXPECT_EQ(ex.epsilon(), 0.05);
  EXPECT_THROW(ExplorerOptions::epsilon_greedy(0.1, 0.2, 0.9), InputError);
}

TEST(Explorer, SameSeedSameChoicesOnEveryPlatform) {
  QTable q = table_with_greedy(2);
  Explorer ex(ExplorerOptions::semi_uniform(0.3));
  auto run = [&](std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the actions
    for (int i = 0; i < 1000; ++i) {
      h ^= static_cast<std::uint64_t>(ex.choose(q, 0, rng));
      h *= 1099511628211ull;
    }
    return h;
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
  // Pinned: std::mt19937_64 and uniform01 are fully specified, so this value
  // must not change between compilers or standard libraries.
  EXPECT_EQ(run(5), kPinnedHash);
}

}  // namespace
}  // namespace cvarl::learn
