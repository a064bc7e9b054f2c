// Speed of the real environment's pieces on one core (docs/real.md):
// camera frames rendered per second (target >= 800 at 160x120 on llvmpipe),
// colour segmentation per frame, a whole rendered observation, both robots'
// observations of a step sequentially and on two threads, and MuJoCo
// physics steps per second.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "cvarl/vision/rendered_camera.h"
#include "cvarl/vision/renderer.h"
#include "cvarl/vision/segmentation.h"
#include "cvarl/world/mujoco_physics.h"

namespace cvarl::vision {
namespace {

world::WorldSpec bench_spec() {
  world::WorldSpec spec;
  world::RobotSpec passer;
  passer.name = "passer";
  passer.role = world::Role::Passer;
  world::RobotSpec shooter = passer;
  shooter.name = "shooter";
  shooter.role = world::Role::Shooter;
  shooter.colour = {0.55, 0.15, 0.95};
  spec.robots = {passer, shooter};
  return spec;
}

// A typical view: the ball, the goal and the other robot in sight.
world::WorldState bench_state() {
  world::WorldState s;
  s.robots.resize(2);
  s.robots[0].pose = {-0.5, 0.0, 0.0};
  s.robots[1].pose = {1.0, 0.6, -2.5};
  s.ball.x = 0.6;
  s.ball.y = -0.2;
  return s;
}

void set_size(world::RealSpec& real, const benchmark::State& state) {
  real.render_width = static_cast<int>(state.range(0));
  real.render_height = static_cast<int>(state.range(0)) * 3 / 4;
}

void BM_RenderFrame(benchmark::State& state) {
  world::RealSpec real;
  set_size(real, state);
  SceneRenderer renderer(bench_spec(), real);
  const world::WorldState s = bench_state();
  int robot = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(renderer.render(s, robot).data);
    robot ^= 1;
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(world::gl_backend_name(renderer.backend()));
}
BENCHMARK(BM_RenderFrame)->Arg(160)->Arg(320)->MeasureProcessCPUTime();

void BM_Segment(benchmark::State& state) {
  const world::WorldSpec spec = bench_spec();
  world::RealSpec real;
  SceneRenderer renderer(spec, real);
  const cv::Mat frame = renderer.render(bench_state(), 0).clone();
  Segmenter seg(palette_for(spec), SegmentationParams{});
  world::Observation out;
  for (auto _ : state) {
    seg.extract(frame, 0, out);
    benchmark::DoNotOptimize(out.targets.data());
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Segment)->MeasureProcessCPUTime();

// Render + (optional pixel noise) + segmentation: one robot's observation.
void BM_RenderedObserve(benchmark::State& state) {
  world::RealSpec real;
  real.pixel_noise = static_cast<double>(state.range(0));
  RenderedCamera camera(bench_spec(), real, 1);
  const world::WorldState s = bench_state();
  world::Observation out;
  int robot = 0;
  for (auto _ : state) {
    camera.observe(s, robot, out);
    benchmark::DoNotOptimize(out.targets.data());
    robot ^= 1;
  }
  state.counters["obs/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderedObserve)->Arg(0)->Arg(6)->MeasureProcessCPUTime();

// Both robots' observations of one step, as Env takes them every step
// (render + noise + segmentation of two 160x120 frames).
void BM_ObserveAllTwoRobots(benchmark::State& state) {
  world::RealSpec real;
  real.pixel_noise = static_cast<double>(state.range(0));
  RenderedCamera camera(bench_spec(), real, 1);
  const world::WorldState s = bench_state();
  std::vector<world::Observation> out(2);
  for (auto& o : out) o.targets.resize(3);
  for (auto _ : state) {
    camera.observe_all(s, out);
    benchmark::DoNotOptimize(out[1].targets.data());
  }
  state.counters["frames/s"] = benchmark::Counter(2.0 * static_cast<double>(state.iterations()),
                                                  benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ObserveAllTwoRobots)->Arg(0)->Arg(4)->ArgName("noise")->MeasureProcessCPUTime();

// A whole real-environment step as Env takes it (MuJoCo control period +
// both robots' rendered observations with paper.toml's pixel noise, random
// actions). Wall-clock time.
void BM_RealStep(benchmark::State& state) {
  world::RealSpec real;
  real.pixel_noise = 4.0;
  real.latency_steps = 1;
  real.motor_noise = 0.05;
  const world::WorldSpec spec = bench_spec();
  world::MujocoPhysics physics(spec, real);
  RenderedCamera camera(spec, real, 1);
  physics.reset(bench_state(), 1);
  std::vector<world::Observation> out(2);
  for (auto& o : out) o.targets.resize(3);
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> pick(0, world::kNumActions - 1);
  world::Action actions[2];
  std::int64_t steps = 0;
  for (auto _ : state) {
    if (steps % 10 == 0)
      actions[0] = world::kActions[pick(rng)], actions[1] = world::kActions[pick(rng)];
    if (steps % 300 == 299) physics.reset(bench_state(), steps);
    physics.step(actions);
    camera.observe_all(physics.state(), out);
    benchmark::DoNotOptimize(out[1].targets.data());
    ++steps;
  }
  state.counters["steps/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RealStep)->MeasureProcessCPUTime()->UseRealTime();

// One camera's frames at 160x120 in wall-clock time, for comparison with
// the two-camera case above.
void BM_RenderFrameWall(benchmark::State& state) {
  world::RealSpec real;
  SceneRenderer renderer(bench_spec(), real);
  const world::WorldState s = bench_state();
  int robot = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(renderer.render(s, robot).data);
    robot ^= 1;
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderFrameWall)->MeasureProcessCPUTime()->UseRealTime();

// One control period (0.1 s = 20 MuJoCo steps) of two robots and the ball
// under random actions.
void BM_MujocoControlStep(benchmark::State& state) {
  world::MujocoPhysics physics(bench_spec(), world::RealSpec{});
  physics.reset(bench_state(), 1);
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> pick(0, world::kNumActions - 1);
  world::Action actions[2];
  std::int64_t steps = 0;
  for (auto _ : state) {
    if (steps % 10 == 0)
      actions[0] = world::kActions[pick(rng)], actions[1] = world::kActions[pick(rng)];
    if (steps % 300 == 299) physics.reset(bench_state(), steps);
    physics.step(actions);
    ++steps;
  }
  state.counters["control_steps/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["mujoco_steps/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * physics.substeps(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MujocoControlStep)->MeasureProcessCPUTime();

}  // namespace
}  // namespace cvarl::vision
