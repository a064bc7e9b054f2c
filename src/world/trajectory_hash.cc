#include "cvarl/world/trajectory_hash.h"

namespace cvarl::world {

void TrajectoryHash::add_bytes(const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash_ ^= p[i];
    hash_ *= 0x100000001b3ULL;  // FNV-1a 64-bit prime
  }
}

void TrajectoryHash::add(const WorldState& state) {
  for (const RobotState& r : state.robots) {
    const double v[5] = {r.pose.x, r.pose.y, r.pose.theta, r.speed, r.steer};
    add_bytes(v, sizeof v);
  }
  const double b[4] = {state.ball.x, state.ball.y, state.ball.vx, state.ball.vy};
  add_bytes(b, sizeof b);
}

}  // namespace cvarl::world
