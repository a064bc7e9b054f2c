// cvarl._cvarl.VectorEnv: N simulated worlds stepped in one call on batched
// arrays, with no Python per world. A world whose episode ends is reset at
// once with its next episode's seed (its row of the returned observations
// is then the new episode's first; the last one is kept in
// final_observations). World i's episode k has the seed
// mix_seed((seed + i) * 1000003 + k), the form of `cvarl simulate`'s.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.h"
#include "cvarl/core/error.h"
#include "cvarl/core/random.h"
#include "world_env.h"

namespace py = pybind11;

namespace cvarl::python {
namespace {

class VectorEnv {
 public:
  VectorEnv(int num_envs, const std::string& config, std::uint64_t seed) : seed_(seed) {
    if (num_envs < 1) throw InputError("num_envs: must be >= 1, got " + std::to_string(num_envs));
    for (int i = 0; i < num_envs; ++i) envs_.emplace_back(config, "sim", 0, false);
    robots_ = envs_.front().robots();
    obs_size_ = observation_size(robots_);
    episodes_.assign(static_cast<std::size_t>(num_envs), 0);
    final_.assign(static_cast<std::size_t>(num_envs * robots_ * obs_size_), 0.0);
    actions_.resize(static_cast<std::size_t>(robots_));
  }

  int size() const { return static_cast<int>(envs_.size()); }

  std::uint64_t episode_seed(int i) const {
    return mix_seed((seed_ + static_cast<std::uint64_t>(i)) * 1000003ULL +
                    episodes_[static_cast<std::size_t>(i)]);
  }

  py::array_t<double> reset(std::optional<std::uint64_t> seed) {
    if (seed) seed_ = *seed;
    py::array_t<double> obs({size(), robots_, obs_size_});
    double* o = obs.mutable_data();
    const std::size_t row = static_cast<std::size_t>(robots_ * obs_size_);
    for (int i = 0; i < size(); ++i) {
      episodes_[static_cast<std::size_t>(i)] = 0;
      envs_[static_cast<std::size_t>(i)].reset(episode_seed(i));
      write_observations(envs_[static_cast<std::size_t>(i)].last().obs, o + row * i);
    }
    return obs;
  }

  py::tuple step(const py::array_t<long, py::array::c_style | py::array::forcecast>& a) {
    const int n = size();
    if (a.ndim() != 2 || a.shape(0) != n || a.shape(1) != robots_) {
      std::string shape;
      for (py::ssize_t i = 0; i < a.ndim(); ++i)
        shape += (i ? ", " : "") + std::to_string(a.shape(i));
      throw InputError("actions: expected shape (" + std::to_string(n) + ", " +
                       std::to_string(robots_) + "), one action index per world and robot, got (" +
                       shape + ")");
    }
    const long* act = a.data();
    for (py::ssize_t k = 0; k < a.size(); ++k) action_of(act[k], static_cast<int>(k % robots_));
    py::array_t<double> obs({n, robots_, obs_size_});
    py::array_t<double> rewards({n, robots_});
    py::array_t<bool> terminated(n), truncated(n);
    py::array_t<int> events(n);
    double* o = obs.mutable_data();
    double* r = rewards.mutable_data();
    bool* te = terminated.mutable_data();
    bool* tr = truncated.mutable_data();
    int* ev = events.mutable_data();
    const std::size_t row = static_cast<std::size_t>(robots_ * obs_size_);
    {
      py::gil_scoped_release release;
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < robots_; ++j) {
          actions_[static_cast<std::size_t>(j)] =
              world::kActions[static_cast<std::size_t>(act[i * robots_ + j])];
        }
        WorldEnv& w = envs_[static_cast<std::size_t>(i)];
        const env::StepResult& s = w.step(actions_);
        for (int j = 0; j < robots_; ++j)
          r[i * robots_ + j] = s.rewards[static_cast<std::size_t>(j)].total();
        te[i] = s.terminated;
        tr[i] = s.truncated;
        ev[i] = event_bits(s.events);
        if (s.terminated || s.truncated) {
          write_observations(s.obs, final_.data() + row * i);
          ++episodes_[static_cast<std::size_t>(i)];
          w.reset(episode_seed(i));
        }
        write_observations(w.last().obs, o + row * i);
      }
    }
    return py::make_tuple(obs, rewards, terminated, truncated, events);
  }

  py::array_t<double> final_observations() const {
    py::array_t<double> out({size(), robots_, obs_size_});
    std::copy(final_.begin(), final_.end(), out.mutable_data());
    return out;
  }

  int robots() const { return robots_; }
  int obs_size() const { return obs_size_; }

 private:
  std::uint64_t seed_;
  std::vector<WorldEnv> envs_;
  std::vector<std::uint64_t> episodes_;
  std::vector<double> final_;
  std::vector<world::Action> actions_;
  int robots_ = 0, obs_size_ = 0;
};

}  // namespace

void bind_vector_env(py::module_& m) {
  py::class_<VectorEnv>(m, "VectorEnv", "N simulated worlds stepped together in C++.")
      .def(py::init<int, const std::string&, std::uint64_t>(), py::arg("num_envs"),
           py::arg("config"), py::arg("seed"))
      .def("reset", &VectorEnv::reset, py::arg("seed") = py::none())
      .def("step", &VectorEnv::step, py::arg("actions"))
      .def("final_observations", &VectorEnv::final_observations)
      .def("episode_seed", &VectorEnv::episode_seed, py::arg("i"))
      .def_property_readonly("num_envs", &VectorEnv::size)
      .def_property_readonly("num_robots", &VectorEnv::robots)
      .def_property_readonly("observation_size", &VectorEnv::obs_size);
}

}  // namespace cvarl::python
