// What a checkpoint holds (experiment/checkpoint.h, checkpoint_json.h,
// trials_file.h) round-trips bit-exactly: recorded trials, doubles,
// outcomes, identification and agents; records of another version or with
// a missing, unknown or impossible key are refused with one line.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include "cvarl/core/error.h"
#include "cvarl/experiment/checkpoint.h"
#include "cvarl/experiment/run.h"
#include "cvarl/experiment/sim_env.h"
#include "experiment_fixture.h"

namespace cvarl::experiment {
namespace {

using nlohmann::json;

TEST(CheckpointFormat, DoublesRoundTripBitExactlyThroughJson) {
  // The premise of the JSON payloads (Q tables, quantiser edges, models):
  // nlohmann's dump and parse give back the same bits for every finite double.
  std::mt19937_64 rng(5);
  std::vector<double> values = {0.0,
                                -0.0,
                                0.1,
                                1.0 / 3.0,
                                std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::max(),
                                -std::numeric_limits<double>::max(),
                                std::nextafter(1.0, 2.0),
                                123456789.123456789};
  while (values.size() < 200000) {
    const double v = std::bit_cast<double>(rng());
    if (std::isfinite(v)) values.push_back(v);
  }
  for (int k = 0; k < 20000; ++k)
    values.push_back(std::ldexp(static_cast<double>(rng() >> 11), -60));
  const json back = json::parse(json(values).dump());
  ASSERT_EQ(back.size(), values.size());
  size_t differ = 0;
  for (size_t k = 0; k < values.size(); ++k) {
    if (std::bit_cast<std::uint64_t>(back[k].get<double>()) !=
        std::bit_cast<std::uint64_t>(values[k])) {
      ++differ;
    }
  }
  EXPECT_EQ(differ, 0u);
}

TEST(CheckpointFormat, RecordedTrialsRoundTripBitExactly) {
  testing::QuietProgress quiet;
  const ExperimentConfig cfg =
      experiment_config_from_toml(testing::tiny_table_with_learning_baseline(), "tiny.toml");
  auto env = make_sim_env(cfg.world);
  const std::vector<TrialRecord> trials = record_random_trials(*env, 3, 42, 1, 8, "random");
  const std::string bytes = encode_trials(trials, 1, 3);
  std::vector<TrialRecord> back;
  decode_trials(bytes, "test.bin", back);
  ASSERT_EQ(back.size(), 2u);
  size_t steps = 0, visible = 0, at_wall = 0;
  for (size_t t = 0; t < 2; ++t) {
    const TrialRecord& a = trials[t + 1];
    const TrialRecord& b = back[t];
    ASSERT_EQ(a.size(), b.size());
    for (size_t s = 0; s < a.size(); ++s, ++steps) {
      ASSERT_EQ(a[s].obs.size(), b[s].obs.size());
      for (size_t r = 0; r < a[s].obs.size(); ++r) {
        ASSERT_EQ(a[s].obs[r].targets.size(), b[s].obs[r].targets.size());
        for (size_t k = 0; k < a[s].obs[r].targets.size(); ++k) {
          const world::Features& fa = a[s].obs[r].targets[k];
          const world::Features& fb = b[s].obs[r].targets[k];
          EXPECT_EQ(fa.kind, fb.kind);
          EXPECT_EQ(fa.robot, fb.robot);
          EXPECT_EQ(fa.visible, fb.visible);
          visible += fa.visible ? 1 : 0;
          EXPECT_EQ(std::memcmp(fa.v.data(), fb.v.data(), sizeof fa.v), 0);
        }
      }
      const world::WorldState& wa = a[s].state;
      const world::WorldState& wb = b[s].state;
      ASSERT_EQ(wa.robots.size(), wb.robots.size());
      for (size_t r = 0; r < wa.robots.size(); ++r) {
        EXPECT_EQ(std::memcmp(&wa.robots[r], &wb.robots[r], sizeof wa.robots[r]), 0);
      }
      EXPECT_EQ(std::memcmp(&wa.ball, &wb.ball, sizeof wa.ball), 0);
      EXPECT_EQ(wa.contacts.robot_robot, wb.contacts.robot_robot);
      EXPECT_EQ(wa.contacts.ball_touched_by, wb.contacts.ball_touched_by);
      EXPECT_EQ(wa.contacts.robots_at_wall, wb.contacts.robots_at_wall);
      EXPECT_EQ(wa.contacts.ball_hit_goal_line, wb.contacts.ball_hit_goal_line);
      EXPECT_EQ(wa.contacts.ball_in_goal, wb.contacts.ball_in_goal);
      EXPECT_EQ(wa.contacts.ball_hit_wall, wb.contacts.ball_hit_wall);
      EXPECT_EQ(wa.contacts.ball_wall_after_touch, wb.contacts.ball_wall_after_touch);
      at_wall += wa.contacts.robots_at_wall != 0 ? 1 : 0;
      EXPECT_EQ(wa.step, wb.step);
      EXPECT_EQ(a[s].actions, b[s].actions);
    }
  }
  EXPECT_GT(steps, 10u);
  EXPECT_GT(visible, 0u);
  EXPECT_GT(at_wall, 0u);                       // random play meets the walls
  EXPECT_EQ(encode_trials(back, 0, 2), bytes);  // and encoding is a function of the trials

  // A truncated or foreign file is refused with the file named.
  std::vector<TrialRecord> sink;
  try {
    decode_trials(std::string_view(bytes).substr(0, bytes.size() / 2), "half.bin", sink);
    ADD_FAILURE() << "a truncated file was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("half.bin"), std::string::npos) << e.what();
  }
  EXPECT_THROW(decode_trials("not a trials file at all", "x.bin", sink), InputError);
  EXPECT_THROW(decode_trials(bytes + "x", "x.bin", sink), InputError);
}

// A one-step trials file of `version` with robots_at_wall = `at_wall`.
std::string one_step_trials_file(std::uint32_t version, std::uint32_t at_wall) {
  std::string b("CVTRIALS", 8);
  auto u32 = [&](std::uint32_t v) {
    for (int k = 0; k < 4; ++k) b.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
  };
  u32(version);
  u32(1);              // trials
  u32(1);              // steps
  u32(0);              // observations
  u32(0);              // robots
  b.append(32, '\0');  // the ball: 4 doubles, all 0
  b.push_back(0);      // robot_robot
  u32(0xffffffffu);    // ball_touched_by -1
  b.push_back(0);      // ball_hit_goal_line
  b.push_back(0);      // ball_in_goal
  b.push_back(1);      // ball_hit_wall
  b.push_back(0);      // ball_wall_after_touch
  u32(at_wall);        // robots_at_wall
  b.append(8, '\0');   // step
  u32(0);              // actions
  b += "END\n";
  return b;
}

TEST(CheckpointFormat, TrialsFilesOfAnotherVersionAreRefused) {
  std::vector<TrialRecord> back;
  decode_trials(one_step_trials_file(kTrialsVersion, 6), "now.bin", back);
  ASSERT_EQ(back.size(), 1u);
  ASSERT_EQ(back[0].size(), 1u);
  EXPECT_EQ(back[0][0].state.contacts.ball_touched_by, -1);
  EXPECT_TRUE(back[0][0].state.contacts.ball_hit_wall);
  EXPECT_FALSE(back[0][0].state.contacts.ball_wall_after_touch);
  EXPECT_EQ(back[0][0].state.contacts.robots_at_wall, 6u);
  EXPECT_EQ(encode_trials(back, 0, 1), one_step_trials_file(kTrialsVersion, 6));
  for (std::uint32_t version : {kTrialsVersion - 1, kTrialsVersion + 1}) {
    std::vector<TrialRecord> sink;
    try {
      decode_trials(one_step_trials_file(version, 0), "old.bin", sink);
      ADD_FAILURE() << "version " << version << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()),
                fmt::format("old.bin: unsupported trials file version {} (expected {})", version,
                            kTrialsVersion));
    }
  }
}

// One outcome through a checkpoint's JSON, and the error of one outcome read.
TrialOutcome round_trip(const TrialOutcome& o) {
  const auto back = outcomes_from_json(json::parse(outcomes_to_json({o}).dump()), "x");
  EXPECT_EQ(back.size(), 1u);
  return back.empty() ? TrialOutcome{} : back[0];
}
std::string error_of_outcome(const json& outcome) {
  try {
    outcomes_from_json(json::array({outcome}), "ck.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CheckpointFormat, OutcomesAreNamedObjectsThatRoundTrip) {
  TrialOutcome o;
  o.goal = true;
  o.pass = true;
  o.clean_pass = true;
  o.collision = true;
  o.steps = 300;
  o.touched_after_pass = true;
  o.shooter_still = true;
  o.shooter_wall_steps = 37;
  o.collision_after_pass = true;
  o.ball_wall_steps = 120;
  o.ball_corner_steps = 45;
  const json j = outcomes_to_json({o});
  ASSERT_TRUE(j.is_array() && j.size() == 1u && j[0].is_object());
  EXPECT_EQ(j[0].size(), 13u);  // every member but accumulate's bookkeeping
  EXPECT_EQ(j[0]["clean_pass"], true);
  EXPECT_EQ(j[0]["steps"], 300);
  const TrialOutcome b = round_trip(o);
  EXPECT_TRUE(b.goal && b.pass && b.clean_pass && b.collision && b.touched_after_pass &&
              b.shooter_still && b.collision_after_pass);
  EXPECT_FALSE(b.ball_out || b.ball_escaped);
  EXPECT_EQ(b.steps, 300);
  EXPECT_EQ(b.shooter_wall_steps, 37);
  EXPECT_EQ(b.ball_wall_steps, 120);
  EXPECT_EQ(b.ball_corner_steps, 45);
  TrialOutcome escaped;
  escaped.pass = escaped.ball_escaped = true;
  const TrialOutcome e = round_trip(escaped);
  EXPECT_TRUE(e.pass && !e.clean_pass && e.ball_escaped && !e.goal);
  EXPECT_EQ(ending(e), Ending::BallEscaped);
}

TEST(CheckpointFormat, OutcomesWithAMissingUnknownOrImpossibleKeyAreRefused) {
  const json good = outcomes_to_json({TrialOutcome{}})[0];
  EXPECT_EQ(error_of_outcome(good), "");
  json missing = good;
  missing.erase("clean_pass");
  EXPECT_EQ(error_of_outcome(missing), "ck.json: outcomes[0]: key 'clean_pass': missing");
  json unknown = good;
  unknown["spin"] = 1;
  EXPECT_EQ(error_of_outcome(unknown), "ck.json: key 'outcomes[0].spin': unknown");
  json number_flag = good;
  number_flag["goal"] = 1;
  EXPECT_EQ(error_of_outcome(number_flag),
            "ck.json: key 'outcomes[0].goal': expected true or false");
  EXPECT_EQ(error_of_outcome(json::array({0, 1, 0, 500})),
            "ck.json: key 'outcomes[0]': expected an object");
  auto with = [&](std::initializer_list<std::pair<const char*, json>> set) {
    json o = good;
    for (const auto& [k, v] : set) o[k] = v;
    return error_of_outcome(o);
  };
  EXPECT_EQ(with({{"clean_pass", true}}), "ck.json: key 'outcomes[0]': clean_pass without a pass");
  EXPECT_EQ(with({{"pass", true}, {"clean_pass", true}}), "");
  EXPECT_EQ(with({{"collision_after_pass", true}}),
            "ck.json: key 'outcomes[0]': collision_after_pass without a collision");
  EXPECT_EQ(with({{"steps", 10}, {"ball_wall_steps", 11}}),
            "ck.json: key 'outcomes[0]': ball_wall_steps more than its steps");
  EXPECT_EQ(with({{"steps", 10}, {"ball_wall_steps", 5}, {"ball_corner_steps", 6}}),
            "ck.json: key 'outcomes[0]': ball_corner_steps more than ball_wall_steps");
  EXPECT_EQ(with({{"steps", 10}, {"shooter_wall_steps", 11}}),
            "ck.json: key 'outcomes[0]': shooter_wall_steps more than its steps");
  EXPECT_EQ(with({{"steps", -1}}),
            "ck.json: outcomes[0]: key 'steps': value -1 outside [0, 2147483647]");
}

TEST(CheckpointFormat, IdentificationRoundTrips) {
  Identification id;
  Table1Row row;
  row.phase = "simulation";
  row.observer = "shooter";
  row.target = "ball";
  row.l = 2;
  row.n = 3;
  row.log_det_R = -12.345678901234567;
  row.aic = std::numeric_limits<double>::infinity();
  sysid::Candidate c{1, 2, -3.25, std::nan("")};
  c.spectral_radius = 0.9;
  row.candidates = {c};
  id.rows = {row};
  const Identification b =
      identification_from_json(json::parse(identification_to_json(id).dump()), "x");
  ASSERT_EQ(b.rows.size(), 1u);
  EXPECT_EQ(b.rows[0].observer, "shooter");
  EXPECT_EQ(b.rows[0].log_det_R, row.log_det_R);
  EXPECT_TRUE(std::isinf(b.rows[0].aic));
  ASSERT_EQ(b.rows[0].candidates.size(), 1u);
  EXPECT_TRUE(std::isnan(b.rows[0].candidates[0].aic));
  EXPECT_EQ(b.rows[0].candidates[0].spectral_radius, 0.9);
}

TEST(CheckpointFormat, LearnedAgentsRoundTripAndActTheSame) {
  testing::QuietProgress quiet;
  const ExperimentConfig cfg =
      experiment_config_from_toml(testing::tiny_table_with_learning_baseline(), "tiny.toml");
  const SimulationResult sim = run_simulation(cfg, 2);
  for (size_t r = 0; r < sim.team.agents.size(); ++r) {
    const Agent& a = *sim.team.agents[r];
    const json j = json::parse(a.to_json().dump());
    auto b = load_agent(j, cfg.world.robots[r].role);
    EXPECT_EQ(b->to_json().dump(), a.to_json().dump());
    EXPECT_EQ(b->describe(), a.describe());
    // The same keys and greedy actions on every replayed state.
    Eigen::MatrixXd states =
        replay_states(*sim.team.sources[r], static_cast<int>(r), sim.estimate_data);
    ASSERT_GT(states.rows(), 10);
    std::mt19937_64 ra(1), rb(1);
    int same = 0;
    for (Eigen::Index k = 0; k < states.rows(); ++k) {
      const Eigen::VectorXd s = states.row(k).transpose();
      same += a.key(s) == b->key(s) ? 1 : 0;
      same += sim.team.agents[r]->act(s, ra, 0.3) == b->act(s, rb, 0.3) ? 1 : 0;
    }
    EXPECT_EQ(same, 2 * states.rows());
  }
  EXPECT_THROW(load_agent(json::parse(R"({"format": "cvarl.modular_agent"})"), world::Role::Passer),
               InputError);
}

// The robot keys of a checkpoint's agents are quoted in messages: a key
// "\n0" is robot 0 to std::stoul, and a damaged agent under it must still
// make a one-line message.
TEST(CheckpointFormat, AgentKeysAreQuotedOnOneLine) {
  const ExperimentConfig cfg =
      experiment_config_from_toml(testing::tiny_table_with_learning_baseline(), "tiny.toml");
  Team team;
  team.agents.resize(cfg.world.robots.size());
  for (const char* key : {"pas\nser", "\n0"}) {
    try {
      restore_agents(json{{key, json::object()}}, cfg.world, team, "state.json");
      ADD_FAILURE() << "restored an agent from an empty object";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind("state.json: key 'agents.", 0), 0u) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  }
}

}  // namespace
}  // namespace cvarl::experiment
