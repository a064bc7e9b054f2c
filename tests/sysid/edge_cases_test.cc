// Numerical edge cases of identification (docs/sysid.md,
// "Edge cases"): rank-deficient inputs, constant or collinear outputs, very
// short data, huge and tiny values. Each ends in a clear InputError or in a
// documented regularised result, and never in a model holding NaN or inf.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <string>

#include "cvarl/core/error.h"
#include "cvarl/sysid/cva.h"
#include "cvarl/sysid/estimator.h"
#include "cvarl/sysid/random_system.h"

namespace cvarl::sysid {
namespace {

// A 3rd-order system with 2 inputs and 2 outputs, 2 episodes.
Dataset sample(long rows = 1500, std::uint64_t seed = 71) {
  return simulate(random_system(3, 2, 2, seed), 2, rows, seed + 1);
}

bool finite(const Model& m) {
  return m.A.allFinite() && m.B.allFinite() && m.C.allFinite() && m.D.allFinite() &&
         m.K.allFinite() && m.R.allFinite() && m.state_map.allFinite() && m.u_mean.allFinite() &&
         m.y_mean.allFinite() && std::isfinite(m.log_det_R) && std::isfinite(m.aic);
}

// identify() must either succeed with a finite model or throw an InputError
// whose message contains `word`; returns whether it succeeded.
std::string error_of(const Dataset& d, const IdentifyOptions& o = {}) {
  try {
    const IdentifyResult r = identify(d, o);
    EXPECT_TRUE(finite(r.model)) << "a non-finite model was returned";
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

Dataset scaled(Dataset d, double factor) {
  for (auto& e : d.episodes) {
    e.u *= factor;
    e.y *= factor;
  }
  return d;
}

// ---- rank-deficient inputs ---------------------------------------------------

TEST(EdgeCases, AnInputThatIsAnAffineCopyOfAnotherIsRegularised) {
  const Dataset d = sample();
  Dataset dup = d;
  for (auto& e : dup.episodes) e.u.col(1) = 2.0 * e.u.col(0).array() + 1.0;
  const IdentifyResult r = identify(dup, {});
  EXPECT_TRUE(finite(r.model));
  // The copy carries nothing new, so the fit can be no better than with
  // u2 left out, and the one-step error stays at the noise floor of the
  // information that is left (u2's true effect is now unexplained noise).
  Dataset one = d;
  one.input_names.pop_back();
  for (auto& e : one.episodes) e.u.conservativeResize(Eigen::NoChange, 1);
  for (auto& e : one.episodes) e.y = e.y;  // same outputs
  const IdentifyResult r1 = identify(one, {});
  EXPECT_NEAR(r.model.log_det_R, r1.model.log_det_R, 1e-2);
  EXPECT_GE(r.model.log_det_R, r1.model.log_det_R - 1e-2);
}

TEST(EdgeCases, AStepInputIsNearlyRankDeficientAndStillFinite) {
  // u1 is 0 for the first half of each episode and 1 after: its future
  // windows are almost collinear across lags.
  Dataset d = sample();
  for (auto& e : d.episodes) {
    const Eigen::Index T = e.u.rows();
    e.u.col(0).head(T / 2).setZero();
    e.u.col(0).tail(T - T / 2).setOnes();
  }
  EXPECT_EQ(error_of(d), "");
}

TEST(EdgeCases, AConstantInputIsAnErrorNamingIt) {
  Dataset d = sample();
  for (auto& e : d.episodes) e.u.col(1).setConstant(-0.25);
  const std::string err = error_of(d);
  EXPECT_NE(err.find("channel 'u2' is constant"), std::string::npos) << err;
}

TEST(EdgeCases, AnInputConstantWithinEachEpisodeButNotOverallIsFinite) {
  // Per-episode constants: the overall spread is not zero, but inside
  // every window the channel does not move (rank-deficient windows).
  Dataset d = sample();
  d.episodes[0].u.col(1).setConstant(-1.0);
  d.episodes[1].u.col(1).setConstant(1.0);
  EXPECT_EQ(error_of(d), "");
}

// ---- constant or collinear outputs ---------------------------------------------

TEST(EdgeCases, AConstantOutputIsAnErrorNamingIt) {
  Dataset d = sample();
  for (auto& e : d.episodes) e.y.col(0).setConstant(1e3);
  const std::string err = error_of(d);
  EXPECT_NE(err.find("channel 'y1' is constant"), std::string::npos) << err;
}

TEST(EdgeCases, AnOutputConstantUpToRoundingIsConstant) {
  // A spread of 1e-14 on a level of 5 is rounding noise (docs: 1e-12 rule).
  Dataset d = sample();
  for (auto& e : d.episodes) {
    for (Eigen::Index t = 0; t < e.y.rows(); ++t) e.y(t, 1) = 5.0 + ((t % 2) ? 1e-14 : -1e-14);
  }
  const std::string err = error_of(d);
  EXPECT_NE(err.find("channel 'y2' is constant"), std::string::npos) << err;
}

TEST(EdgeCases, CollinearOutputsAreRegularisedAndTheRidgeShowsInLogDetR) {
  // y2 = 2 - 3 y1 exactly. The ridge keeps every factorisation defined
  // (docs/sysid.md, "Edge cases"): the model is that of y1 alone, y2 is
  // predicted through the copy, and the dependent direction of R has the
  // ridge's variance, so log|R| drops by about log(ridge) (a Table 1 caveat).
  Dataset d = sample();
  for (auto& e : d.episodes) e.y.col(1) = -3.0 * e.y.col(0).array() + 2.0;
  Dataset one = d;
  one.output_names.pop_back();
  for (auto& e : one.episodes) e.y.conservativeResize(Eigen::NoChange, 1);
  const IdentifyResult r = identify(d, {});
  const IdentifyResult r1 = identify(one, {});
  ASSERT_TRUE(finite(r.model));
  EXPECT_EQ(r.model.n, r1.model.n);
  const PredictionErrors e = evaluate(r.model, d), e1 = evaluate(r1.model, one);
  EXPECT_NEAR(e.one_step_mse[0] / e1.one_step_mse[0], 1.0, 0.02);
  EXPECT_NEAR(e.one_step_mse[1] / e.one_step_mse[0], 9.0, 0.2);
  EXPECT_LT(r.model.log_det_R, r1.model.log_det_R - 10.0)
      << r.model.log_det_R << " vs " << r1.model.log_det_R;
}

TEST(EdgeCases, NearlyCollinearOutputsGiveAFiniteModel) {
  // y2 = y1 plus a little independent noise: a legitimate, if poorly
  // conditioned, record.
  Dataset d = sample();
  std::uint64_t s = 12345;
  for (auto& e : d.episodes) {
    for (Eigen::Index t = 0; t < e.y.rows(); ++t) {
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      const double noise = (static_cast<double>(s >> 11) / 9007199254740992.0 - 0.5) * 1e-3;
      e.y(t, 1) = e.y(t, 0) + noise;
    }
  }
  const IdentifyResult r = identify(d, {});
  EXPECT_TRUE(finite(r.model));
  EXPECT_GT(r.model.R.determinant(), 0.0);  // the innovation covariance stays positive
}

// ---- very short data -------------------------------------------------------------

TEST(EdgeCases, TheShortestRecordForALagIsAcceptedAndOneRowLessIsNot) {
  // max lag L = 2, d = 4 channels: 2 (2 L d) + 1 = 33 windows of 2L rows,
  // i.e. 36 rows in one episode.
  IdentifyOptions o;
  o.max_lag = 2;
  Dataset d = simulate(random_system(2, 2, 2, 81), 1, 36, 82);
  EXPECT_EQ(error_of(d, o), "");
  d.episodes[0].u.conservativeResize(35, Eigen::NoChange);
  d.episodes[0].y.conservativeResize(35, Eigen::NoChange);
  const std::string err = error_of(d, o);
  EXPECT_NE(err.find("too few samples for max lag 2"), std::string::npos) << err;
  EXPECT_NE(err.find("32 windows"), std::string::npos) << err;
}

TEST(EdgeCases, EpisodesShorterThanAWindowGiveNoWindows) {
  // 40 episodes of 3 rows: 120 rows, but a window of L = 2 needs 4 rows.
  const Dataset d = simulate(random_system(2, 1, 1, 83), 40, 3, 84);
  IdentifyOptions o;
  o.max_lag = 2;
  const std::string err = error_of(d, o);
  EXPECT_NE(err.find("120 rows give 0 windows"), std::string::npos) << err;
}

TEST(EdgeCases, OneRowIsAnError) {
  Dataset d = simulate(random_system(1, 1, 1, 85), 1, 1, 86);
  const std::string err = error_of(d);
  EXPECT_NE(err.find("too few rows"), std::string::npos) << err;
}

// ---- huge and tiny values ---------------------------------------------------------

TEST(EdgeCases, HugeValuesGiveTheSameOrderAndAScaledModel) {
  const Dataset d = sample();
  const IdentifyResult base = identify(d, {});
  const IdentifyResult big = identify(scaled(d, 1e150), {});
  ASSERT_TRUE(finite(big.model));
  EXPECT_EQ(big.model.n, base.model.n);
  EXPECT_EQ(big.model.l, base.model.l);
  // Identification is scale-equivariant: log|R| shifts by q log(1e300).
  EXPECT_NEAR(big.model.log_det_R - base.model.log_det_R, 2 * std::log(1e300), 1e-6 * 1400);
  EXPECT_NEAR(big.model.R(0, 0) / (base.model.R(0, 0) * 1e300), 1.0, 1e-9);
}

TEST(EdgeCases, TinyValuesGiveTheSameOrderAndAScaledModel) {
  const Dataset d = sample();
  const IdentifyResult base = identify(d, {});
  const IdentifyResult tiny = identify(scaled(d, 1e-150), {});
  ASSERT_TRUE(finite(tiny.model));
  EXPECT_EQ(tiny.model.n, base.model.n);
  EXPECT_EQ(tiny.model.l, base.model.l);
  EXPECT_NEAR(tiny.model.R(0, 0) / (base.model.R(0, 0) * 1e-300), 1.0, 1e-9);
}

TEST(EdgeCases, ValuesWhoseSquaresUnderflowAreNotMistakenForConstants) {
  // 1e-170 squared is 0 in double precision; the channel still moves.
  const std::string err = error_of(scaled(sample(), 1e-170));
  EXPECT_EQ(err.find("is constant"), std::string::npos) << err;
}

TEST(EdgeCases, ValuesBeyondTheModelsRangeAreAClearError) {
  // At 1e200 the data-unit innovation covariance would be ~1e400.
  const std::string err = error_of(scaled(sample(), 1e200));
  EXPECT_NE(err.find("too large"), std::string::npos) << err;
  EXPECT_NE(err.find("rescale"), std::string::npos) << err;
}

TEST(EdgeCases, HugeInputsGiveTheSameOrderAndAScaledModel) {
  // Only the inputs at 1e300 (near the top of a double): B and D shrink by
  // 1e-300, the outputs and their covariance stay where they were.
  const Dataset d = sample();
  Dataset big = d;
  for (auto& e : big.episodes) e.u *= 1e300;
  const IdentifyResult a = identify(d, {});
  const IdentifyResult b = identify(big, {});
  ASSERT_TRUE(finite(b.model));
  EXPECT_EQ(b.model.n, a.model.n);
  EXPECT_NEAR(b.model.log_det_R, a.model.log_det_R, 1e-6 * std::abs(a.model.log_det_R));
  const PredictionErrors ea = evaluate(a.model, d), eb = evaluate(b.model, big);
  EXPECT_NEAR(eb.one_step_mse[0] / ea.one_step_mse[0], 1.0, 1e-6);
}

TEST(EdgeCases, AnOutputThatCopiesAnInputIsAFeedthroughWithAFiniteModel) {
  // y2 = u1 exactly: no dynamics and no noise in that output, so its
  // innovation is zero and R is singular but for the ridge (as for
  // collinear outputs). The model predicts it through D and stays finite.
  Dataset d = sample();
  for (auto& e : d.episodes) e.y.col(1) = e.u.col(0);
  const IdentifyResult r = identify(d, {});
  ASSERT_TRUE(finite(r.model));
  const PredictionErrors e = evaluate(r.model, d);
  EXPECT_LT(e.one_step_mse[1], 1e-6 * e.one_step_mse[0]);
  EXPECT_NEAR(r.model.D(1, 0), 1.0, 1e-6);
}

TEST(EdgeCases, ChannelsOnWildlyDifferentScalesAreHandledByTheScaling) {
  Dataset d = sample();
  Dataset mixed = d;
  for (auto& e : mixed.episodes) {
    e.u.col(0) *= 1e120;
    e.y.col(1) *= 1e-120;
  }
  const IdentifyResult a = identify(d, {});
  const IdentifyResult b = identify(mixed, {});
  ASSERT_TRUE(finite(b.model));
  EXPECT_EQ(a.model.n, b.model.n);
  // Prediction errors scale with the channel: y1 unchanged, y2 by 1e-240.
  const PredictionErrors ea = evaluate(a.model, d), eb = evaluate(b.model, mixed);
  EXPECT_NEAR(eb.one_step_mse[0] / ea.one_step_mse[0], 1.0, 1e-6);
  EXPECT_NEAR(eb.one_step_mse[1] / (ea.one_step_mse[1] * 1e-240), 1.0, 1e-6);
}

}  // namespace
}  // namespace cvarl::sysid
