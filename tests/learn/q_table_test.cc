// QTable: greedy queries, file round trip, and refusal of non-finite values
// at write and at load.
#include "cvarl/learn/q_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <random>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/core/random.h"

namespace cvarl::learn {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("cvarl_learn_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(QTable, GreedyTiesGoToTheLowestIndex) {
  QTable q(3);
  EXPECT_EQ(q.num_actions(), 7);
  EXPECT_EQ(q.best_action(0), 0);  // all zeros
  q.set(1, 2, 0.4);
  q.set(1, 5, 0.4);
  EXPECT_EQ(q.best_action(1), 2);
  EXPECT_EQ(q.max_value(1), 0.4);
  for (int a = 0; a < 7; ++a) q.set(2, a, -1.0 - a);
  EXPECT_EQ(q.best_action(2), 0);
  EXPECT_EQ(q.max_value(2), -1.0);
}

TEST(QTable, SaveLoadRoundTripIsIdentical) {
  fs::path dir = temp_dir("qtable_roundtrip");
  std::mt19937_64 rng(11);
  QTable q(50);
  for (int s = 0; s < 50; ++s) {
    for (int a = 0; a < 7; ++a) q.set(s, a, (uniform01(rng) - 0.5) * std::pow(10.0, a - 3));
  }
  q.set(3, 3, 5e-324);  // a denormal survives too
  q.save(dir / "q.json");
  QTable back = QTable::load(dir / "q.json");
  EXPECT_EQ(back, q);
  back.save(dir / "q2.json");
  EXPECT_EQ(read_text_file(dir / "q.json"), read_text_file(dir / "q2.json"));
  fs::remove_all(dir);
}

TEST(QTable, NonFiniteValuesAreRefusedAtWrite) {
  fs::path dir = temp_dir("qtable_nan_write");
  QTable q(4);
  q.set(3, 2, std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(q.all_finite());
  std::string msg = error_of([&] { q.save(dir / "q.json"); });
  EXPECT_NE(msg.find("q.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find("values[3][2]"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(dir / "q.json"));
  q.set(3, 2, std::numeric_limits<double>::infinity());
  EXPECT_THROW(q.save(dir / "q.json"), InputError);
  fs::remove_all(dir);
}

TEST(QTable, NonFiniteOrMalformedValuesAreRefusedAtLoad) {
  fs::path dir = temp_dir("qtable_nan_load");
  const std::string head =
      R"({"format":"cvarl.qtable","version":1,"num_states":2,"num_actions":2,"values":)";
  const std::pair<std::string, std::string> cases[] = {
      {"[[0,1],[null,2]]", "values[1][0]"},
      {"[[0,1],[1e999,2]]", "1e999"},  // overflow is caught by the parser
      {"[[0,1],[2]]", "values[1]"},
      {"[[0,1]]", "values"},
      {"[[0,\"x\"],[1,2]]", "values[0][1]"},
  };
  for (const auto& [body, key] : cases) {
    write_file_atomic(dir / "bad.json", head + body + "}");
    std::string msg = error_of([&] { QTable::load(dir / "bad.json"); });
    EXPECT_NE(msg.find("bad.json"), std::string::npos) << body << ": " << msg;
    EXPECT_NE(msg.find(key), std::string::npos) << body << ": " << msg;
  }
  write_file_atomic(dir / "nan.json", head + "[[0,NaN],[1,2]]}");
  EXPECT_THROW(QTable::load(dir / "nan.json"), InputError);
  write_file_atomic(dir / "fmt.json", R"({"format":"other","version":1})");
  EXPECT_THROW(QTable::load(dir / "fmt.json"), InputError);
  EXPECT_THROW(QTable::load(dir / "missing.json"), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cvarl::learn
