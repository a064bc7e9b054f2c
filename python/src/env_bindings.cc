// One soccer world (world_env.h) as cvarl._cvarl.Env, the random policy of
// `cvarl simulate`, and the seed mixer; cvarl/env.py builds the PettingZoo
// parallel API on top.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstring>
#include <string>
#include <vector>

#include "bindings.h"
#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/core/random.h"
#include "cvarl/env/feature_columns.h"
#include "cvarl/env/random_policy.h"
#include "experiment/png_encode.h"
#include "world_env.h"

namespace py = pybind11;

namespace cvarl::python {
namespace {

using IntArray = py::array_t<long, py::array::c_style | py::array::forcecast>;

py::array_t<double> observations(const WorldEnv& w) {
  const int r = w.robots();
  py::array_t<double> out({r, observation_size(r)});
  write_observations(w.last().obs, out.mutable_data());
  return out;
}

std::vector<world::Action> actions_of(const IntArray& a, int robots) {
  if (a.ndim() != 1 || a.shape(0) != robots) {
    std::string shape;
    for (py::ssize_t i = 0; i < a.ndim(); ++i)
      shape += (i ? ", " : "") + std::to_string(a.shape(i));
    throw InputError("actions: expected shape (" + std::to_string(robots) +
                     ",), one action index per robot, got (" + shape + ")");
  }
  std::vector<world::Action> out(static_cast<std::size_t>(robots));
  const long* p = a.data();
  for (int i = 0; i < robots; ++i) out[static_cast<std::size_t>(i)] = action_of(p[i], i);
  return out;
}

int action_index(const world::Action& a) {
  for (int k = 0; k < world::kNumActions; ++k)
    if (world::kActions[static_cast<std::size_t>(k)] == a) return k;
  return 0;
}

py::dict state_dict(const world::WorldState& s) {
  py::list robots;
  for (const world::RobotState& r : s.robots) {
    robots.append(py::make_tuple(r.pose.x, r.pose.y, r.pose.theta, r.speed, r.steer));
  }
  py::dict d;
  d["robots"] = robots;
  d["ball"] = py::make_tuple(s.ball.x, s.ball.y, s.ball.vx, s.ball.vy);
  d["step"] = s.step;
  return d;
}

struct RandomPolicy {
  RandomPolicy(int robots, std::uint64_t seed, int max_hold)
      : policy((check(robots, max_hold), robots), seed, max_hold),
        actions(static_cast<std::size_t>(robots)) {}
  static void check(int robots, int max_hold) {
    if (robots < 1) throw InputError("num_robots: must be >= 1");
    if (max_hold < 1) throw InputError("max_hold: must be >= 1");
  }
  env::RandomHoldPolicy policy;
  std::vector<world::Action> actions;
};

}  // namespace

void bind_env(py::module_& m) {
  m.def("mix_seed", &mix_seed, py::arg("x"), "SplitMix64 finaliser of core/random.h.");
  m.def(
      "save_png",
      [](const std::string& path,
         const py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>& rgb) {
        if (rgb.ndim() != 3 || rgb.shape(2) != 3 || rgb.shape(0) < 1 || rgb.shape(1) < 1) {
          throw InputError("image: expected an H x W x 3 array of RGB bytes");
        }
        const int h = static_cast<int>(rgb.shape(0)), w = static_cast<int>(rgb.shape(1));
        write_file_atomic(
            path, experiment::encode_png_rgb(rgb.data(), w, h, static_cast<std::size_t>(w) * 3));
      },
      py::arg("path"), py::arg("rgb"));
  m.def("actions", [] {
    std::vector<std::pair<int, int>> out;
    for (const world::Action& a : world::kActions) out.emplace_back(a.v, a.phi);
    return out;
  });

  py::class_<WorldEnv>(m, "Env", "One soccer world (sim or real) with flat observation rows.")
      .def(py::init<const std::string&, const std::string&, std::uint64_t, bool, bool, bool>(),
           py::arg("config"), py::arg("world"), py::arg("seed"), py::arg("hashing") = true,
           py::arg("experiment_camera") = false, py::arg("scripted_keepers") = true)
      .def(
          "reset",
          [](WorldEnv& w, std::uint64_t seed) {
            w.reset(seed);
            return observations(w);
          },
          py::arg("seed"))
      .def(
          "step",
          [](WorldEnv& w, const IntArray& a) {
            const std::vector<world::Action> actions = actions_of(a, w.robots());
            const env::StepResult& r = w.step(actions);
            py::array_t<double> rewards({w.robots(), 2});
            double* p = rewards.mutable_data();
            for (const env::RobotReward& rr : r.rewards) {
              *p++ = rr.task;
              *p++ = rr.collision;
            }
            return py::make_tuple(observations(w), rewards, r.terminated, r.truncated,
                                  event_bits(r.events));
          },
          py::arg("actions"))
      .def("observations", &observations)
      .def(
          "played", [](const WorldEnv& w, int robot) { return action_index(w.played(robot)); },
          py::arg("robot"))
      .def_property_readonly("scripted_keepers", &WorldEnv::has_scripted_keepers)
      .def(
          "camera_image",
          [](const WorldEnv& w, int robot) -> py::object {
            const cv::Mat* m = w.camera_image(robot);
            if (m == nullptr) return py::none();
            py::array_t<std::uint8_t> out({m->rows, m->cols, 3});
            for (int r = 0; r < m->rows; ++r) {
              std::memcpy(out.mutable_data(r, 0, 0), m->ptr(r),
                          static_cast<std::size_t>(m->cols) * 3);
            }
            return out;
          },
          py::arg("robot"))
      .def("state", [](WorldEnv& w) { return state_dict(w.env().state()); })
      .def_property_readonly("hash", &WorldEnv::hash)
      .def_property_readonly("world", &WorldEnv::world)
      .def_property_readonly("num_robots", &WorldEnv::robots)
      .def_property_readonly("observation_size",
                             [](const WorldEnv& w) { return observation_size(w.robots()); })
      .def_property_readonly("step_limit", [](WorldEnv& w) { return w.env().spec().step_limit; })
      .def_property_readonly("robot_names",
                             [](WorldEnv& w) {
                               std::vector<std::string> out;
                               for (const auto& r : w.env().spec().robots) out.push_back(r.name);
                               return out;
                             })
      .def_property_readonly(
          "robot_roles",
          [](WorldEnv& w) {
            std::vector<std::string> out;
            for (const auto& r : w.env().spec().robots)
              out.push_back(world::role_name(r.role));
            return out;
          })
      .def_property_readonly("field",
                             [](WorldEnv& w) {
                               const world::WorldSpec& s = w.env().spec();
                               py::dict d;
                               d["length"] = s.field.length;
                               d["width"] = s.field.width;
                               d["goal_width"] = s.goal.width;
                               d["ball_radius"] = s.ball.radius;
                               py::list bodies;
                               for (const auto& r : s.robots)
                                 bodies.append(py::make_tuple(r.length, r.width));
                               d["robots"] = bodies;
                               return d;
                             })
      // Column names of robot i's observation row: "<target>.<feature>" and
      // "<target>.visible", the CSV's without the robot prefix.
      .def("observation_names", [](WorldEnv& w, int robot) {
        if (robot < 0 || robot >= w.robots()) throw InputError("robot index out of range");
        const world::WorldSpec& spec = w.env().spec();
        world::Observation o;
        world::lay_out_observation(robot, w.robots(), o);
        std::vector<std::string> out;
        for (const world::Features& f : o.targets) {
          const std::string t = env::target_name(spec, f);
          for (const char* name : env::feature_names(f.kind)) out.push_back(t + "." + name);
          out.push_back(t + ".visible");
        }
        return out;
      });

  py::class_<RandomPolicy>(
      m, "RandomHoldPolicy",
      "Every robot holds a uniformly drawn action for 1..max_hold steps (env/random_policy.h).")
      .def(py::init<int, std::uint64_t, int>(), py::arg("num_robots"), py::arg("seed"),
           py::arg("max_hold") = 10)
      .def(
          "reset", [](RandomPolicy& p, std::uint64_t seed) { p.policy.reset(seed); },
          py::arg("seed"))
      .def("act", [](RandomPolicy& p) {
        p.policy.act(p.actions);
        py::array_t<long> out(static_cast<py::ssize_t>(p.actions.size()));
        for (std::size_t i = 0; i < p.actions.size(); ++i)
          out.mutable_data()[i] = action_index(p.actions[i]);
        return out;
      });
}

}  // namespace cvarl::python
