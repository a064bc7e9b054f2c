// Everything `cvarl report` reads from a run directory (docs/report.md), as
// plain data. Only results.json is required; curves.csv, replays/*.json,
// frames/*/index.json, config.toml and provenance.json are optional, and a
// missing one leaves its part empty. A file that is present but malformed is
// an InputError whose one-line message names the file and the key at fault.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace cvarl::report {

// Counts of a batch of trials (results.json "evaluation", "table2", ...;
// docs/formats.md, "results.json"). Every key is required.
struct Metrics {
  int trials = 0;
  int shoot_success = 0;
  int pass_success = 0;
  // Trials with a clean pass (docs/protocol.md, "Passes"), of the pass_success.
  int clean_pass = 0;
  int collisions = 0;
  double avg_steps = 0;
  // How the trials ended: one count per kEndingKeys entry, in that order,
  // summing to trials.
  std::vector<int> endings;
  // Trials in which a shooter stood still for 10 s after the pass.
  int shooter_still = 0;
  // Steps in which a shooter was pressed against a wall, summed over the trials.
  long long shooter_wall_steps = 0;
  // Trials with a robot-robot collision in a step after the pass, of the `collisions`.
  int collisions_after_pass = 0;
  // Steps with the ball within experiment::kBallWallMargin of a wall, and of
  // two walls (a corner), summed over the trials.
  long long ball_wall_steps = 0;
  long long ball_corner_steps = 0;
};

// The keys of results.json's "endings" (docs/protocol.md, "How the trials
// ended"): experiment::ending_name of each Ending, in its order of precedence.
extern const std::vector<std::string> kEndingKeys;

// One (l, n) tried during order selection.
struct OrderCandidate {
  int l = 0, n = 0;
  double log_det_R = 0, aic = 0;
};

// One row of Table 1: the model one observer identified for one target.
struct Table1Entry {
  std::string phase;  // "simulation" or "real"
  std::string observer, target;
  int l = 0, n = 0;
  double log_det_R = 0, aic = 0;
  bool lag_at_cap = false, order_at_cap = false;  // the choice lies on the search bound
  std::vector<OrderCandidate> candidates;  // may be empty
};

// One learner of one turn of the CVA robots (results.json "restarts", with
// [schedule] restarts > 1): `turn` is the entry's robot ("passer",
// "shooter", "passer_again", "shooter_final").
struct LearnerScore {
  std::string turn;
  int learner = 0;
  double score = 0;
};

struct Results {
  std::uint64_t seed = 0;
  std::vector<Table1Entry> table1;
  std::map<std::string, Metrics> evaluation;  // "sim", "real"
  std::optional<Metrics> before, after;       // Table 2, when the real world ran
  std::string transfer;  // table2.transfer: the run's [learn] transfer rule ("" if absent)
  // Baselines in the simulation, "cva" first then the others by name.
  std::vector<std::pair<std::string, Metrics>> comparison;
  nlohmann::json swap;                 // null when absent; rendered generically
  std::vector<LearnerScore> learners;  // the CVA method's restarts, in file order
};

// One learning curve of curves.csv: `phase` "cva:passer" splits into
// method "cva" and stage "passer".
struct CurveSeries {
  std::string method, stage, metric;
  std::vector<double> trial_end, value;
};

struct Pose {
  double x = 0, y = 0, theta = 0;
};

struct ReplayRobot {
  std::string name, role;
  double length = 0.45, width = 0.35;
};

struct ReplayStep {
  int t = 0;
  std::vector<Pose> robots;  // in ReplayRobot order
  double ball_x = 0, ball_y = 0;
  std::vector<std::string> events;  // "pass", "collision", "goal", "ball_out", ...
};

// A sample trial (replays/<name>.json). Field frame: origin at the centre,
// x toward the goal on the wall x = +length/2, y to the left.
struct Replay {
  std::string name;   // file stem, e.g. "sim_eval_0"
  std::string world;  // "sim" or "real"
  double field_length = 4, field_width = 3, goal_width = 1.2, ball_radius = 0.11;
  double corner_fillet = 0;  // field.corner_fillet, m (absent: 0)
  std::vector<ReplayRobot> robots;
  std::vector<ReplayStep> steps;
};

// One target in a camera frame, features in normalised image coordinates.
struct FrameTarget {
  std::string kind;  // "ball", "goal" or "robot"
  bool visible = false;
  std::vector<double> features;
};

struct CameraFrame {
  int t = 0;
  std::string robot;
  std::filesystem::path image;  // absolute path of the PNG
  std::vector<FrameTarget> targets;
};

// frames/<name>/index.json: the camera frames of one real-world trial.
struct CameraTrial {
  std::string name;
  std::vector<CameraFrame> frames;
};

struct RunData {
  std::filesystem::path dir;
  Results results;
  std::vector<CurveSeries> curves;
  std::vector<Replay> replays;       // sorted by name
  std::vector<CameraTrial> cameras;  // sorted by name
  std::string config_toml;           // empty when absent
  nlohmann::json provenance;         // null when absent
};

// Parsers of the single files; `source` names the file in error messages.
Results parse_results(const std::string& text, const std::string& source);
std::vector<CurveSeries> parse_curves_csv(const std::string& text, const std::string& source);
Replay parse_replay(const std::string& text, const std::string& source, const std::string& name);
CameraTrial parse_frame_index(const std::string& text, const std::filesystem::path& index_file,
                              const std::string& name);

// Reads DIR/results.json alone. Throws InputError when `dir` or
// results.json is missing or malformed.
Results load_results(const std::filesystem::path& dir);

// Reads the whole run directory. Throws InputError when `dir` or
// results.json is missing or any present file is malformed.
RunData load_run(const std::filesystem::path& dir);

}  // namespace cvarl::report
