#include <gtest/gtest.h>

#include <filesystem>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/sysid/cva.h"
#include "cvarl/sysid/random_system.h"

namespace cvarl::sysid {
namespace {

namespace fs = std::filesystem;

Model identified() {
  const Model truth = random_system(3, 2, 3, 51);
  return identify(simulate(truth, 2, 1500, 52), IdentifyOptions{}).model;
}

TEST(ModelJson, SaveLoadRoundTripsBitForBit) {
  const Model a = identified();
  const fs::path path = fs::temp_directory_path() / "cvarl_model_roundtrip.json";
  save_model(a, path);
  const Model b = load_model(path);
  fs::remove(path);
  EXPECT_EQ(a.l, b.l);
  EXPECT_EQ(a.n, b.n);
  EXPECT_TRUE(a.A == b.A && a.B == b.B && a.C == b.C && a.D == b.D && a.K == b.K && a.R == b.R);
  EXPECT_TRUE(a.u_mean == b.u_mean && a.y_mean == b.y_mean && a.state_map == b.state_map);
  EXPECT_EQ(a.input_names, b.input_names);
  EXPECT_EQ(a.output_names, b.output_names);
  EXPECT_EQ(a.log_det_R, b.log_det_R);
  EXPECT_EQ(a.aic, b.aic);
  EXPECT_EQ(model_to_json(a).dump(), model_to_json(b).dump());
}

TEST(ModelJson, ContractKeysAlone) {
  const Model a = identified();
  nlohmann::json j = model_to_json(a);
  for (const char* k :
       {"m", "q", "R", "state_map", "input_names", "output_names", "log_det_R", "aic"})
    j.erase(k);
  const Model b = model_from_json(j, "min.json");
  EXPECT_TRUE(a.A == b.A && a.K == b.K);
  EXPECT_EQ(b.output_names[0], "y1");
  EXPECT_EQ(b.state_map.rows(), a.n);
  EXPECT_EQ(b.state_map.cols(), a.l * (a.m + a.q));
}

TEST(ModelJson, BadShapesTypesAndMissingKeysAreInputErrors) {
  const nlohmann::json good = model_to_json(identified());
  auto expect_error = [&](nlohmann::json j, const std::string& key) {
    try {
      model_from_json(j, "m.json");
      ADD_FAILURE() << "no error for " << key;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  auto j = good;
  j.erase("A");
  expect_error(j, "'A'");
  j = good;
  j["C"][0].push_back(1.0);
  expect_error(j, "'C'");
  j = good;
  j["K"][0][0] = "x";
  expect_error(j, "'K'");
  j = good;
  j["B"][0][0] = nullptr;  // how NaN would be written
  expect_error(j, "'B'");
  j = good;
  j["n"] = -1;
  expect_error(j, "'n'");
  j = good;
  j["q"] = 7;
  expect_error(j, "'q'");
  const fs::path path = fs::temp_directory_path() / "cvarl_bad_model.json";
  write_file_atomic(path, "{ not json");
  EXPECT_THROW(load_model(path), InputError);
  fs::remove(path);
}

}  // namespace
}  // namespace cvarl::sysid
