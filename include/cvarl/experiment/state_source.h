// Where a robot's learning state comes from. The paper's method is
// CvaStateSource: the robot's local predictive models (one CVA model per
// target) run online on its own actions and camera features. The baselines
// of the comparison use the other sources: raw image features (no model),
// a window of recent observations and actions (Lin's window-Q), and the
// true relative state read from the simulator (an upper reference).
//
// A state vector is made of segments, one per target (ball, goal, each other
// robot), so that modules can pick the targets they need.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "cvarl/sysid/estimator.h"
#include "cvarl/sysid/model.h"
#include "cvarl/world/spec.h"
#include "cvarl/world/types.h"

namespace cvarl::experiment {

struct Segment {
  std::string target;  // "ball", "goal" or a robot's name
  int offset = 0;      // first entry in the state vector
  int size = 0;        // entries, the visibility entry (if any) included
  // Index in the state vector of the target's visibility entry (1 in view,
  // 0 not; the segment's last entry), or -1 for sources without one.
  int visibility = -1;
};

class StateSource {
 public:
  virtual ~StateSource() = default;
  // Trial start: forget every history.
  virtual void reset() = 0;
  // The robot's observation at time t (before it chooses u(t)). `ws` is the
  // true world state, read only by the true-state reference.
  virtual void observe(const world::Observation& obs, const world::WorldState& ws) = 0;
  // The action u(t) the robot took.
  virtual void commit(const world::Action& a) = 0;
  virtual const Eigen::VectorXd& state() const = 0;
  virtual const std::vector<Segment>& segments() const = 0;
  virtual std::unique_ptr<StateSource> clone() const = 0;
  // Called after observe(): state() becomes the source's prediction of the
  // state once the commands `pending` (oldest first) have acted, for a
  // robot that acts on its commands late (experiment/delayed_action_source.h).
  // The CVA source predicts with its models (sysid::OnlineEstimator::ahead);
  // sources without a model keep their state.
  virtual void look_ahead(const std::vector<world::Action>& pending) { (void)pending; }
};

// Which targets robot `robot` models: the ball, the goal (shooters only: the
// passer's task does not involve the goal, as in the paper's Table 1), and
// every other robot. Indices into world::Observation::targets.
std::vector<int> modelled_targets(const world::WorldSpec& spec, int robot);
std::string target_name(const world::WorldSpec& spec, int robot, int target_index);

// The paper's state: per target, the leading `axes` entries of the CVA
// decision state (sysid/estimator.h) and a visibility entry (1 visible, 0 not).
// While a target is out of view its estimator runs on its own prediction
// (innovation zero) instead of the out-of-view zeros.
std::unique_ptr<StateSource> make_cva_source(const world::WorldSpec& spec, int robot,
                                             const std::vector<sysid::Model>& models, int axes);

// Raw image features: per target a few leading features (ball cx, cy, h;
// goal centroid x, area; robot cx, w) and the visibility entry.
std::unique_ptr<StateSource> make_raw_source(const world::WorldSpec& spec, int robot);

// Window-Q: the raw source's entries at t and t-1..t-(window-1), and the
// last action's v and phi.
std::unique_ptr<StateSource> make_window_source(const world::WorldSpec& spec, int robot,
                                                int window);

// True relative state: per target its distance and bearing in the robot's
// frame (for robots also their relative heading), from the simulator, and
// the camera's visibility entry (so quantiles can be taken where the robot
// sees the target, as for the other sources).
std::unique_ptr<StateSource> make_true_source(const world::WorldSpec& spec, int robot);

}  // namespace cvarl::experiment
