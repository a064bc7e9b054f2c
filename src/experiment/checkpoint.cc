#include "cvarl/experiment/checkpoint.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <csignal>
#include <cstring>
#include <limits>
#include <set>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/core/printable.h"
#include "cvarl/experiment/agent.h"
#include "cvarl/learn/json_util.h"
#include "cvarl/sysid/model.h"

namespace cvarl::experiment {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kFormat = "cvarl.checkpoint";
constexpr const char* kStepFormat = "cvarl.checkpoint_step";
constexpr char kTrialsMagic[8] = {'C', 'V', 'T', 'R', 'I', 'A', 'L', 'S'};

// The binary trial format writes every field of these structs; a new field
// must be added to encode_trials/decode_trials (and this check updated).
static_assert(sizeof(world::RobotState) == 5 * sizeof(double));
static_assert(sizeof(world::BallState) == 4 * sizeof(double));
static_assert(sizeof(world::Features) == 2 * sizeof(int) + 8 + 11 * sizeof(double));
static_assert(sizeof(world::Action) == 2 * sizeof(int));
static_assert(sizeof(world::Contacts) == 4 * sizeof(int));  // 6 fields, 2 of them 4 bytes

[[noreturn]] void damaged(const std::string& where, const std::string& what) {
  throw InputError(where + ": " + what);
}

// ---- little-endian bytes -------------------------------------------------

class Writer {
 public:
  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u32(std::uint32_t v) {
    for (int k = 0; k < 4; ++k) u8(static_cast<std::uint8_t>(v >> (8 * k)));
  }
  void u64(std::uint64_t v) {
    for (int k = 0; k < 8; ++k) u8(static_cast<std::uint8_t>(v >> (8 * k)));
  }
  void i32(int v) { u32(static_cast<std::uint32_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void bytes(const char* p, size_t n) { out_.append(p, n); }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(std::string_view in, const std::string& where) : in_(in), where_(where) {}
  std::uint8_t u8() {
    need(1);
    return static_cast<std::uint8_t>(in_[pos_++]);
  }
  std::uint32_t u32() {
    need(4);
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k)
      v |= std::uint32_t{static_cast<std::uint8_t>(in_[pos_++])} << (8 * k);
    return v;
  }
  std::uint64_t u64() {
    need(8);
    std::uint64_t v = 0;
    for (int k = 0; k < 8; ++k)
      v |= std::uint64_t{static_cast<std::uint8_t>(in_[pos_++])} << (8 * k);
    return v;
  }
  int i32() { return static_cast<int>(u32()); }
  double f64() { return std::bit_cast<double>(u64()); }
  std::string_view bytes(size_t n) {
    need(n);
    std::string_view v = in_.substr(pos_, n);
    pos_ += n;
    return v;
  }
  // A count that must fit in what is left at `min_bytes` per item.
  std::uint32_t count(size_t min_bytes, const char* what) {
    std::uint32_t n = u32();
    if (min_bytes > 0 && n > (in_.size() - pos_) / min_bytes) {
      damaged(where_, fmt::format("{} count {} larger than the file", what, n));
    }
    return n;
  }
  bool at_end() const { return pos_ == in_.size(); }

 private:
  void need(size_t n) {
    if (in_.size() - pos_ < n) damaged(where_, "truncated");
  }
  std::string_view in_;
  const std::string& where_;
  size_t pos_ = 0;
};

// ---- JSON numbers that may not be finite -------------------------------

json number(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}

double number_from(const json& j, const std::string& where, const std::string& key) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const std::string& s = j.get_ref<const std::string&>();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  damaged(where, "key '" + key + "': expected a number");
}

int int_from(const json& j, const std::string& where, const std::string& key) {
  return static_cast<int>(learn::integer_in(j, where, key, std::numeric_limits<int>::min(),
                                            std::numeric_limits<int>::max()));
}

std::string step_file_name(const std::string& step) { return step + ".json"; }

void remove_temporaries(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    if (it->is_regular_file(ec) &&
        it->path().filename().string().find(".tmp.") != std::string::npos) {
      fs::remove(it->path(), ec);
    }
  }
}

void make_dir(const fs::path& p) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec || !fs::is_directory(p)) {
    throw InputError(
        fmt::format("{}: cannot create the checkpoint directory: {}", p.string(), ec.message()));
  }
}

}  // namespace

// ---- recorded trials ---------------------------------------------------------

std::string encode_trials(const std::vector<TrialRecord>& trials, size_t from, size_t to) {
  Writer w;
  w.bytes(kTrialsMagic, sizeof kTrialsMagic);
  w.u32(kTrialsVersion);
  w.u32(static_cast<std::uint32_t>(to - from));
  for (size_t t = from; t < to; ++t) {
    const TrialRecord& trial = trials[t];
    w.u32(static_cast<std::uint32_t>(trial.size()));
    for (const StepRecord& s : trial) {
      w.u32(static_cast<std::uint32_t>(s.obs.size()));
      for (const world::Observation& o : s.obs) {
        w.u32(static_cast<std::uint32_t>(o.targets.size()));
        for (const world::Features& f : o.targets) {
          w.u8(static_cast<std::uint8_t>(f.kind));
          w.i32(f.robot);
          w.u8(f.visible ? 1 : 0);
          for (double v : f.v) w.f64(v);
        }
      }
      const world::WorldState& ws = s.state;
      w.u32(static_cast<std::uint32_t>(ws.robots.size()));
      for (const world::RobotState& r : ws.robots) {
        w.f64(r.pose.x);
        w.f64(r.pose.y);
        w.f64(r.pose.theta);
        w.f64(r.speed);
        w.f64(r.steer);
      }
      w.f64(ws.ball.x);
      w.f64(ws.ball.y);
      w.f64(ws.ball.vx);
      w.f64(ws.ball.vy);
      w.u8(ws.contacts.robot_robot ? 1 : 0);
      w.i32(ws.contacts.ball_touched_by);
      w.u8(ws.contacts.ball_hit_goal_line ? 1 : 0);
      w.u8(ws.contacts.ball_in_goal ? 1 : 0);
      w.u8(ws.contacts.ball_hit_wall ? 1 : 0);
      w.u8(ws.contacts.ball_wall_after_touch ? 1 : 0);
      w.u32(ws.contacts.robots_at_wall);
      w.u64(static_cast<std::uint64_t>(ws.step));
      w.u32(static_cast<std::uint32_t>(s.actions.size()));
      for (const world::Action& a : s.actions) {
        w.i32(a.v);
        w.i32(a.phi);
      }
    }
  }
  w.bytes("END\n", 4);
  return w.take();
}

void decode_trials(std::string_view bytes, const std::string& where,
                   std::vector<TrialRecord>& out) {
  Reader r(bytes, where);
  if (r.bytes(sizeof kTrialsMagic) != std::string_view(kTrialsMagic, sizeof kTrialsMagic)) {
    damaged(where, "not a cvarl trials file");
  }
  const std::uint32_t version = r.u32();
  if (version != kTrialsVersion) {
    damaged(where, fmt::format("unsupported trials file version {} (expected {})", version,
                               kTrialsVersion));
  }
  auto flag = [&](const char* what) {
    std::uint8_t b = r.u8();
    if (b > 1) damaged(where, fmt::format("{}: expected 0 or 1, got {}", what, b));
    return b == 1;
  };
  const std::uint32_t trials = r.count(4, "trial");
  for (std::uint32_t t = 0; t < trials; ++t) {
    TrialRecord trial(r.count(4 + 4 + 8 * 4 + 9 + 8 + 4, "step"));
    for (StepRecord& s : trial) {
      s.obs.resize(r.count(4, "observation"));
      for (world::Observation& o : s.obs) {
        o.targets.resize(r.count(6 + 88, "target"));
        for (world::Features& f : o.targets) {
          std::uint8_t kind = r.u8();
          if (kind > static_cast<std::uint8_t>(world::TargetKind::Robot)) {
            damaged(where, fmt::format("target kind {} unknown", kind));
          }
          f.kind = static_cast<world::TargetKind>(kind);
          f.robot = r.i32();
          f.visible = flag("visible");
          for (double& v : f.v) v = r.f64();
        }
      }
      world::WorldState& ws = s.state;
      ws.robots.resize(r.count(40, "robot"));
      for (world::RobotState& rs : ws.robots) {
        rs.pose.x = r.f64();
        rs.pose.y = r.f64();
        rs.pose.theta = r.f64();
        rs.speed = r.f64();
        rs.steer = r.f64();
      }
      ws.ball.x = r.f64();
      ws.ball.y = r.f64();
      ws.ball.vx = r.f64();
      ws.ball.vy = r.f64();
      ws.contacts.robot_robot = flag("robot_robot");
      ws.contacts.ball_touched_by = r.i32();
      ws.contacts.ball_hit_goal_line = flag("ball_hit_goal_line");
      ws.contacts.ball_in_goal = flag("ball_in_goal");
      ws.contacts.ball_hit_wall = flag("ball_hit_wall");
      ws.contacts.ball_wall_after_touch = flag("ball_wall_after_touch");
      ws.contacts.robots_at_wall = r.u32();
      ws.step = static_cast<std::int64_t>(r.u64());
      s.actions.resize(r.count(8, "action"));
      for (world::Action& a : s.actions) {
        a.v = r.i32();
        a.phi = r.i32();
      }
    }
    out.push_back(std::move(trial));
  }
  if (r.bytes(4) != "END\n" || !r.at_end()) damaged(where, "trailing or missing end marker");
}

// ---- outcomes and identification -----------------------------------------

namespace {

// The members of TrialOutcome a checkpoint holds (all but accumulate's
// bookkeeping `still`), by name.
constexpr std::array<const char*, 8> kOutcomeFlags = {
    "goal",     "pass",         "clean_pass",         "collision",
    "ball_out", "ball_escaped", "touched_after_pass", "shooter_still"};
constexpr std::array<const char*, 4> kOutcomeCounts = {"steps", "shooter_wall_steps",
                                                       "ball_wall_steps", "ball_corner_steps"};
constexpr const char* kCollisionAfterPass = "collision_after_pass";

json outcome_to_json(const TrialOutcome& o) {
  return {{"goal", o.goal},
          {"pass", o.pass},
          {"clean_pass", o.clean_pass},
          {"collision", o.collision},
          {"steps", o.steps},
          {"ball_out", o.ball_out},
          {"ball_escaped", o.ball_escaped},
          {"touched_after_pass", o.touched_after_pass},
          {"shooter_still", o.shooter_still},
          {"shooter_wall_steps", o.shooter_wall_steps},
          {kCollisionAfterPass, o.collision_after_pass},
          {"ball_wall_steps", o.ball_wall_steps},
          {"ball_corner_steps", o.ball_corner_steps}};
}

TrialOutcome outcome_from_json(const json& j, const std::string& where, const std::string& key) {
  if (!j.is_object()) damaged(where, "key '" + key + "': expected an object");
  const std::string at = where + ": " + key;
  auto flag = [&](const char* name) {
    const json& v = learn::member(j, at, name);
    if (!v.is_boolean())
      damaged(where, fmt::format("key '{}.{}': expected true or false", key, name));
    return v.get<bool>();
  };
  auto count = [&](const char* name) {
    return static_cast<int>(learn::integer_in(learn::member(j, at, name), at, name, 0,
                                              std::numeric_limits<int>::max()));
  };
  for (const auto& [name, value] : j.items()) {
    const bool known =
        name == kCollisionAfterPass ||
        std::find(kOutcomeFlags.begin(), kOutcomeFlags.end(), name) != kOutcomeFlags.end() ||
        std::find(kOutcomeCounts.begin(), kOutcomeCounts.end(), name) != kOutcomeCounts.end();
    if (!known) damaged(where, fmt::format("key '{}.{}': unknown", key, printable(name)));
  }
  TrialOutcome o;
  o.goal = flag("goal");
  o.pass = flag("pass");
  o.clean_pass = flag("clean_pass");
  o.collision = flag("collision");
  o.steps = count("steps");
  o.ball_out = flag("ball_out");
  o.ball_escaped = flag("ball_escaped");
  o.touched_after_pass = flag("touched_after_pass");
  o.shooter_still = flag("shooter_still");
  o.shooter_wall_steps = count("shooter_wall_steps");
  o.collision_after_pass = flag(kCollisionAfterPass);
  o.ball_wall_steps = count("ball_wall_steps");
  o.ball_corner_steps = count("ball_corner_steps");
  // What one trial can hold: a clean pass is a pass, a collision after the
  // pass one of its collisions, and the step counts within its steps.
  auto require = [&](bool ok, const char* what) {
    if (!ok) damaged(where, fmt::format("key '{}': {}", key, what));
  };
  require(!o.clean_pass || o.pass, "clean_pass without a pass");
  require(!o.collision_after_pass || o.collision, "collision_after_pass without a collision");
  require(o.shooter_wall_steps <= o.steps, "shooter_wall_steps more than its steps");
  require(o.ball_wall_steps <= o.steps, "ball_wall_steps more than its steps");
  require(o.ball_corner_steps <= o.ball_wall_steps, "ball_corner_steps more than ball_wall_steps");
  return o;
}

}  // namespace

json outcomes_to_json(const std::vector<TrialOutcome>& outcomes) {
  json out = json::array();
  for (const auto& o : outcomes) out.push_back(outcome_to_json(o));
  return out;
}

std::vector<TrialOutcome> outcomes_from_json(const json& j, const std::string& where) {
  if (!j.is_array()) damaged(where, "key 'outcomes': expected an array");
  std::vector<TrialOutcome> out;
  out.reserve(j.size());
  for (size_t k = 0; k < j.size(); ++k) {
    out.push_back(outcome_from_json(j[k], where, fmt::format("outcomes[{}]", k)));
  }
  return out;
}

json identification_to_json(const Identification& id) {
  json rows = json::array();
  for (const Table1Row& r : id.rows) {
    json cands = json::array();
    for (const sysid::Candidate& c : r.candidates) {
      cands.push_back({{"l", c.l},
                       {"n", c.n},
                       {"log_det_R", number(c.log_det_R)},
                       {"aic", number(c.aic)},
                       {"spectral_radius", number(c.spectral_radius)},
                       {"predictor_radius", number(c.predictor_radius)}});
    }
    rows.push_back({{"phase", r.phase},
                    {"observer", r.observer},
                    {"target", r.target},
                    {"l", r.l},
                    {"n", r.n},
                    {"log_det_R", number(r.log_det_R)},
                    {"aic", number(r.aic)},
                    {"candidates", std::move(cands)}});
  }
  json models = json::array();
  for (const auto& per_robot : id.models) {
    json m = json::array();
    for (const sysid::Model& model : per_robot) m.push_back(sysid::model_to_json(model));
    models.push_back(std::move(m));
  }
  return {{"rows", std::move(rows)}, {"models", std::move(models)}};
}

Identification identification_from_json(const json& j, const std::string& where) {
  Identification id;
  const json& rows = learn::member(j, where, "rows");
  if (!rows.is_array()) damaged(where, "key 'rows': expected an array");
  for (size_t k = 0; k < rows.size(); ++k) {
    const std::string w = fmt::format("{}: rows[{}]", where, k);
    const json& r = rows[k];
    Table1Row row;
    row.phase = learn::string_in(learn::member(r, w, "phase"), w, "phase");
    row.observer = learn::string_in(learn::member(r, w, "observer"), w, "observer");
    row.target = learn::string_in(learn::member(r, w, "target"), w, "target");
    row.l = int_from(learn::member(r, w, "l"), w, "l");
    row.n = int_from(learn::member(r, w, "n"), w, "n");
    row.log_det_R = number_from(learn::member(r, w, "log_det_R"), w, "log_det_R");
    row.aic = number_from(learn::member(r, w, "aic"), w, "aic");
    const json& cands = learn::member(r, w, "candidates");
    if (!cands.is_array()) damaged(w, "key 'candidates': expected an array");
    for (size_t c = 0; c < cands.size(); ++c) {
      const std::string wc = fmt::format("{}: candidates[{}]", w, c);
      const json& v = cands[c];
      auto value = [&](const char* name) {
        return number_from(learn::member(v, wc, name), wc, name);
      };
      sysid::Candidate cand{int_from(learn::member(v, wc, "l"), wc, "l"),
                            int_from(learn::member(v, wc, "n"), wc, "n"), value("log_det_R"),
                            value("aic")};
      cand.spectral_radius = value("spectral_radius");
      cand.predictor_radius = value("predictor_radius");
      row.candidates.push_back(cand);
    }
    id.rows.push_back(std::move(row));
  }
  const json& models = learn::member(j, where, "models");
  if (!models.is_array()) damaged(where, "key 'models': expected an array");
  for (size_t r = 0; r < models.size(); ++r) {
    if (!models[r].is_array())
      damaged(where, fmt::format("key 'models[{}]': expected an array", r));
    std::vector<sysid::Model> per_robot;
    for (size_t k = 0; k < models[r].size(); ++k) {
      per_robot.push_back(
          sysid::model_from_json(models[r][k], fmt::format("{}: models[{}][{}]", where, r, k)));
    }
    id.models.push_back(std::move(per_robot));
  }
  return id;
}

// ---- agents -----------------------------------------------------------------

json agents_to_json(const Team& team, const std::vector<size_t>& robots) {
  json out = json::object();
  for (size_t r : robots) {
    if (team.agents[r]) out[std::to_string(r)] = team.agents[r]->to_json();
  }
  return out;
}

void restore_agents(const json& j, const world::WorldSpec& spec, Team& team,
                    const std::string& where) {
  if (!j.is_object()) damaged(where, "key 'agents': expected an object");
  for (const auto& [key, agent] : j.items()) {
    size_t r = spec.robots.size();
    try {
      size_t used = 0;
      r = std::stoul(key, &used);
      if (used != key.size()) r = spec.robots.size();
    } catch (const std::exception&) {
    }
    if (r >= spec.robots.size() || r >= team.agents.size()) {
      damaged(where, "key 'agents." + printable(key) + "': not a robot index");
    }
    try {
      team.agents[r] = load_agent(agent, spec.robots[r].role);
    } catch (const InputError& e) {
      damaged(where, fmt::format("key 'agents.{}': {}", printable(key), e.what()));
    } catch (const json::exception& e) {
      damaged(where, fmt::format("key 'agents.{}': {}", printable(key), printable(e.what(), 200)));
    }
  }
}

// ---- the checkpoint ----------------------------------------------------------

bool Checkpoint::exists(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "state.json", ec);
}

std::unique_ptr<Checkpoint> Checkpoint::create(const fs::path& dir, json identity,
                                               CheckpointOptions options) {
  std::error_code ec;
  fs::remove_all(dir, ec);
  if (ec)
    throw InputError(
        fmt::format("{}: cannot remove the old checkpoint: {}", dir.string(), ec.message()));
  make_dir(dir / "steps");
  make_dir(dir / "records");
  std::unique_ptr<Checkpoint> ck(new Checkpoint());
  ck->dir_ = dir;
  ck->identity_ = std::move(identity);
  ck->options_ = options;
  ck->commit();
  return ck;
}

std::unique_ptr<Checkpoint> Checkpoint::open(const fs::path& dir, CheckpointOptions options) {
  const fs::path file = dir / "state.json";
  const std::string where = file.string();
  if (!exists(dir)) throw InputError(where + ": no checkpoint to resume");
  json m = learn::parse_json(read_text_file(file), where);
  learn::expect_format(m, where, kFormat, kManifestVersion);
  std::unique_ptr<Checkpoint> ck(new Checkpoint());
  std::error_code ec;
  ck->dir_ = dir;
  ck->options_ = options;
  ck->identity_ = learn::member(m, where, "identity");
  if (!ck->identity_.is_object()) damaged(where, "key 'identity': expected an object");
  const json& complete = learn::member(m, where, "complete");
  if (!complete.is_boolean()) damaged(where, "key 'complete': expected true or false");
  ck->complete_ = complete.get<bool>();
  ck->total_written_ = int_from(learn::member(m, where, "checkpoints"), where, "checkpoints");
  const json& finished = learn::member(m, where, "finished");
  if (!finished.is_array()) damaged(where, "key 'finished': expected an array");
  for (size_t k = 0; k < finished.size(); ++k) {
    ck->finished_.push_back(learn::string_in(finished[k], where, fmt::format("finished[{}]", k)));
  }
  ck->partial_ = learn::member(m, where, "partial");
  if (!ck->partial_.is_null()) {
    learn::string_in(learn::member(ck->partial_, where + ": partial", "step"), where,
                     "partial.step");
    if (!learn::member(ck->partial_, where + ": partial", "payload").is_object()) {
      damaged(where, "key 'partial.payload': expected an object");
    }
  }
  const json& history = learn::member(m, where, "history");
  if (!history.is_array()) damaged(where, "key 'history': expected an array");
  for (size_t k = 0; k < history.size(); ++k) {
    const std::string w = fmt::format("{}: history[{}]", where, k);
    Progress::Record rec;
    rec.label = learn::string_in(learn::member(history[k], w, "label"), w, "label");
    rec.unit = learn::string_in(learn::member(history[k], w, "unit"), w, "unit");
    rec.done = learn::integer_in(learn::member(history[k], w, "done"), w, "done", 0,
                                 std::numeric_limits<long long>::max());
    rec.seconds = learn::finite_number(learn::member(history[k], w, "seconds"), w, "seconds");
    ck->earlier_history_.push_back(rec);
  }
  ck->history_ = history;
  ck->resumed_steps_ = static_cast<int>(ck->finished_.size());
  if (!ck->partial_.is_null()) ck->resumed_partial_ = ck->partial_["step"].get<std::string>();
  if (!ck->complete_) {
    remove_temporaries(dir);
    make_dir(dir / "steps");
    make_dir(dir / "records");
  } else if (fs::exists(dir / "steps", ec) || fs::exists(dir / "records", ec)) {
    // Killed while complete() was removing them.
    fs::remove_all(dir / "steps", ec);
    fs::remove_all(dir / "records", ec);
    remove_temporaries(dir);
  }
  return ck;
}

bool Checkpoint::finished(const std::string& step) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& s : finished_) {
    if (s == step) return true;
  }
  return false;
}

json Checkpoint::load(const std::string& step) const {
  const fs::path file = dir_ / "steps" / step_file_name(step);
  const std::string where = file.string();
  json j = learn::parse_json(read_text_file(file), where);
  learn::expect_format(j, where, kStepFormat, kStepVersion);
  if (learn::string_in(learn::member(j, where, "step"), where, "step") != step) {
    damaged(where, "key 'step': expected \"" + step + "\"");
  }
  return learn::member(j, where, "payload");
}

void Checkpoint::finish(const std::string& step, const json& payload) {
  const json j = {
      {"format", kStepFormat}, {"version", kStepVersion}, {"step", step}, {"payload", payload}};
  write_file_atomic(dir_ / "steps" / step_file_name(step), j.dump() + "\n");
  std::lock_guard<std::mutex> lock(mutex_);
  if (std::find(finished_.begin(), finished_.end(), step) == finished_.end()) {
    finished_.push_back(step);
  }
  // (another thread's step in progress stays in the manifest)
  if (!partial_.is_null() && partial_["step"] == step) partial_ = nullptr;
  commit();
}

json Checkpoint::partial(const std::string& step) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (partial_.is_null() || partial_["step"] != step) return nullptr;
  return partial_["payload"];
}

std::string Checkpoint::source_of(const std::string& step) const {
  if (finished(step)) return (dir_ / "steps" / step_file_name(step)).string();
  return (dir_ / "state.json").string() + ": partial step " + step;
}

void Checkpoint::save_partial(const std::string& step, json payload) {
  std::lock_guard<std::mutex> lock(mutex_);
  partial_ = {{"step", step}, {"payload", std::move(payload)}};
  commit();
}

std::string Checkpoint::write_records(const std::string& name,
                                      const std::vector<TrialRecord>& trials, size_t from,
                                      size_t to) {
  write_file_atomic(dir_ / "records" / (name + ".bin"), encode_trials(trials, from, to));
  return name;
}

void Checkpoint::read_records(const std::string& name, std::vector<TrialRecord>& out) const {
  const fs::path file = dir_ / "records" / (name + ".bin");
  decode_trials(read_text_file(file), file.string(), out);
}

void Checkpoint::commit() {
  if (!complete_) {
    // Every bar of the processes before this one and of this one so far;
    // the complete manifest keeps the last checkpoint's.
    history_ = json::array();
    auto add = [&](const Progress::Record& r) {
      history_.push_back(
          {{"label", r.label}, {"unit", r.unit}, {"done", r.done}, {"seconds", r.seconds}});
    };
    for (const auto& r : earlier_history_) add(r);
    for (const auto& r : Progress::history()) add(r);
  }
  const json m = {{"format", kFormat},
                  {"version", kManifestVersion},
                  {"identity", identity_},
                  {"complete", complete_},
                  {"checkpoints", complete_ ? total_written_ : total_written_ + 1},
                  {"finished", finished_},
                  {"partial", partial_},
                  {"history", history_}};
  write_file_atomic(dir_ / "state.json", m.dump() + "\n");
  if (complete_) return;
  ++total_written_;
  ++written_;
  if (options_.kill_at > 0 && written_ == options_.kill_at) std::raise(SIGKILL);
  if (options_.stop_after > 0 && written_ == options_.stop_after) throw CheckpointStop();
}

void Checkpoint::complete() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (complete_) return;
  complete_ = true;
  partial_ = nullptr;
  commit();
  std::error_code ec;
  fs::remove_all(dir_ / "steps", ec);
  fs::remove_all(dir_ / "records", ec);
  remove_temporaries(dir_);
}

void complete_checkpoint(const fs::path& dir) {
  if (!Checkpoint::exists(dir)) return;
  Checkpoint::open(dir, {})->complete();
}

// ---- checkpointed steps ------------------------------------------------------

std::vector<TrialOutcome> checkpointed_trials(Checkpoint* ck, const std::string& step,
                                              const std::function<env::Env&()>& env,
                                              const world::WorldSpec& spec, Team& team,
                                              const std::vector<Behaviour>& behaviour,
                                              TrialOptions opt, int every,
                                              std::vector<TrialRecord>* record, int keep_records) {
  if (ck == nullptr) return run_trials(env(), team, behaviour, opt, record);
  if (record != nullptr && !record->empty()) {
    throw std::logic_error("checkpointed_trials: the record must start empty");
  }
  std::vector<size_t> learners;
  for (size_t i = 0; i < behaviour.size() && i < team.agents.size(); ++i) {
    if (behaviour[i] == Behaviour::Learn && team.agents[i]) learners.push_back(i);
  }
  const size_t keep =
      keep_records < 0 ? std::numeric_limits<size_t>::max() : static_cast<size_t>(keep_records);
  const std::string where = ck->source_of(step);
  std::vector<std::string> chunks;
  size_t saved = 0;  // recorded trials [0, saved) are in `chunks`

  auto restore = [&](const json& p) {
    std::vector<TrialOutcome> out = outcomes_from_json(learn::member(p, where, "outcomes"), where);
    if (static_cast<int>(out.size()) > opt.trials) {
      damaged(where, fmt::format("{} outcomes for a phase of {} trials", out.size(), opt.trials));
    }
    const json& agents = learn::member(p, where, "agents");
    for (size_t r : learners) {
      if (!agents.is_object() || !agents.contains(std::to_string(r))) {
        damaged(where, fmt::format("key 'agents': no agent of robot {}, which learns in it", r));
      }
    }
    restore_agents(agents, spec, team, where);
    const json& names = learn::member(p, where, "records");
    if (!names.is_array()) damaged(where, "key 'records': expected an array");
    for (size_t k = 0; k < names.size(); ++k) {
      chunks.push_back(learn::string_in(names[k], where, fmt::format("records[{}]", k)));
      if (record != nullptr && keep > 0) ck->read_records(chunks.back(), *record);
    }
    saved = static_cast<size_t>(learn::integer_in(learn::member(p, where, "saved_records"), where,
                                                  "saved_records", 0, opt.trials));
    if (record != nullptr && keep > 0 &&
        (record->size() != saved || saved != std::min(out.size(), keep))) {
      damaged(where, fmt::format("{} recorded trials for {} outcomes", record->size(), out.size()));
    }
    return out;
  };
  if (ck->finished(step)) return restore(ck->load(step));

  auto payload = [&](const std::vector<TrialOutcome>& o) {
    if (record != nullptr) {
      const size_t upto = std::min(record->size(), keep);
      if (upto > saved) {
        chunks.push_back(
            ck->write_records(fmt::format("{}.{}-{}", step, saved, upto), *record, saved, upto));
        saved = upto;
      }
    }
    return json{{"trials", o.size()},
                {"outcomes", outcomes_to_json(o)},
                {"agents", agents_to_json(team, learners)},
                {"records", chunks},
                {"saved_records", saved}};
  };
  std::vector<TrialOutcome> prior;
  if (const json p = ck->partial(step); !p.is_null()) {
    prior = restore(p);
    opt.resume = &prior;
  }
  const int total = opt.trials;
  opt.after_trial = [&](int done, const std::vector<TrialOutcome>& o) {
    if (every > 0 && done < total && done % every == 0) ck->save_partial(step, payload(o));
  };
  std::vector<TrialOutcome> out = static_cast<int>(prior.size()) < total
                                      ? run_trials(env(), team, behaviour, opt, record)
                                      : prior;
  ck->finish(step, payload(out));
  return out;
}

}  // namespace cvarl::experiment
