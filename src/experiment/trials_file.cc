// The binary trials file of a checkpoint (records/*.bin, docs/formats.md):
// recorded trials as little-endian bytes, bit-exact, with its magic and
// version.
#include "cvarl/experiment/trials_file.h"

#include <fmt/format.h>

#include <bit>
#include <cstdint>

#include "experiment/checkpoint_errors.h"

namespace cvarl::experiment {

using internal::damaged;

namespace {

constexpr char kTrialsMagic[8] = {'C', 'V', 'T', 'R', 'I', 'A', 'L', 'S'};

// The binary trial format writes every field of these structs; a new field
// must be added to encode_trials/decode_trials (and this check updated).
static_assert(sizeof(world::RobotState) == 5 * sizeof(double));
static_assert(sizeof(world::BallState) == 4 * sizeof(double));
static_assert(sizeof(world::Features) == 2 * sizeof(int) + 8 + 11 * sizeof(double));
static_assert(sizeof(world::Action) == 2 * sizeof(int));
static_assert(sizeof(world::Contacts) == 4 * sizeof(int));  // 6 fields, 2 of them 4 bytes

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

}  // namespace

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

}  // namespace cvarl::experiment
