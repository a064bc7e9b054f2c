// Real records from DaISy (../shared/data/daisy): fit the first two thirds,
// judge the last third.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <ostream>

#include "cvarl/core/csv.h"
#include "cvarl/sysid/cva.h"
#include "cvarl/sysid/estimator.h"

namespace cvarl::sysid {
namespace {

struct Record {
  const char* file;
  std::vector<std::string> inputs, outputs;
  // ballbeam's plant is unstable in open loop: a simulation driven by the
  // inputs alone drifts, so only its one-step fit is judged.
  bool judge_free_run = true;
};

void PrintTo(const Record& r, std::ostream* os) { *os << r.file; }

std::filesystem::path daisy_dir() {
  return std::filesystem::path(CVARL_SOURCE_DIR) / ".." / "shared" / "data" / "daisy";
}

class Daisy : public ::testing::TestWithParam<Record> {};

TEST_P(Daisy, StableModelPredictsFarBetterThanTheMean) {
  const Record& rec = GetParam();
  const auto path = daisy_dir() / (std::string(rec.file) + ".csv");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no DaISy data at " << path;
  const Dataset all = dataset_from_csv(read_csv(path), rec.inputs, rec.outputs, "");
  Dataset fit, judge;
  split_episodes(all, 2.0 / 3.0, &fit, &judge);
  const IdentifyResult r = identify(fit, IdentifyOptions{});
  const PredictionErrors err = evaluate(r.model, judge);
  // Predicting the mean: the variance of each judged output around y_mean.
  const Eigen::MatrixXd& y = judge.episodes[0].y;
  double mean_mse = 0;
  for (int j = 0; j < y.cols(); ++j)
    mean_mse += (y.col(j).array() - r.model.y_mean(j)).square().mean();
  mean_mse /= static_cast<double>(y.cols());
  std::printf("%s: l=%d n=%d rho(A)=%.3f one-step %.3g free-run %.3g mean %.3g\n", rec.file,
              r.model.l, r.model.n, r.spectral_radius, err.one_step_total, err.free_run_total,
              mean_mse);
  EXPECT_TRUE(r.stable());
  EXPECT_LT(err.one_step_total, 0.25 * mean_mse);
  if (rec.judge_free_run) {
    EXPECT_LT(err.free_run_total, mean_mse);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Records, Daisy,
    ::testing::Values(
        Record{"dryer", {"u_voltage"}, {"y_air_temp"}},
        Record{"ballbeam", {"u_beam_angle"}, {"y_ball_position"}, false},
        Record{"robot_arm", {"u_torque"}, {"y_arm_acceleration"}},
        Record{"CD_player_arm", {"u1_force", "u2_force"}, {"y1_tracking", "y2_tracking"}},
        Record{"glassfurnace",
               {"u1_heat", "u2_heat", "u3_heat"},
               {"y1_temp", "y2_temp", "y3_temp", "y4_temp", "y5_temp", "y6_temp"}},
        // flutter is nearly noise-free (one-step MSE below 1e-4 of the
        // variance): AIC keeps adding states up to the cap and the free run
        // of such a model drifts, so only its one-step fit is judged.
        Record{"flutter", {"u"}, {"y"}, false}, Record{"exchanger", {"u_liquid_rate"}, {"y_outlet_temp"}}),
    [](const auto& info) { return std::string(info.param.file); });

}  // namespace
}  // namespace cvarl::sysid
