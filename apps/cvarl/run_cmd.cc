// `cvarl run`: the paper's whole experiment into a run directory.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>

#include "command.h"
#include "cvarl/core/error.h"
#include "cvarl/core/printable.h"
#include "cvarl/experiment/run.h"
#include "cvarl/report/report.h"

namespace {

// CVARL_TEST_KILL_AT=k: the process kills itself (SIGKILL) right after its
// k-th checkpoint, for the crash tests (tests/cli/resume_cli_test.cc).
int kill_at_from_env() {
  const char* v = std::getenv("CVARL_TEST_KILL_AT");
  if (v == nullptr || *v == '\0') return 0;
  char* end = nullptr;
  long k = std::strtol(v, &end, 10);
  if (*end != '\0' || k < 0 || k > 1000000000) {
    throw cvarl::InputError(std::string("CVARL_TEST_KILL_AT: expected a checkpoint count, got '") +
                            cvarl::printable(v) + "'");
  }
  return static_cast<int>(k);
}

cvarl::app::Command kRun(
    "run", "Run the paper's protocol (simulation, then the real world) into a run directory",
    [](CLI::App& sub) {
      auto opt = std::make_shared<cvarl::experiment::RunOptions>();
      // Every core of the machine by default (results are the same for any count).
      opt->threads = static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 64u));
      opt->config = CVARL_SOURCE_DIR "/configs/paper.toml";
      auto* config = sub.add_option("--config", opt->config, "Experiment config (TOML)")
                         ->check(CLI::ExistingFile);
      auto* seed =
          sub.add_option("--seed", opt->seed, "Run seed; the same seed gives the same results.json")
              ->check(cvarl::app::seed_validator());
      auto* out = sub.add_option("--out", opt->out, "Run directory to write");
      auto* resume = sub.add_option(
          "--resume", opt->out,
          "Finish the killed or interrupted run in this directory from its checkpoint (config "
          "and seed are the run's); results.json is the same as an uninterrupted run's");
      resume->excludes(out);
      auto* world = sub.add_option("--world", opt->world,
                                   "sim: the simulation only; both: then transfer to the real "
                                   "world (default)")
                        ->check(CLI::IsMember({"sim", "both"}));
      auto* baselines =
          sub.add_flag("!--no-baselines", opt->baselines, "Skip the baseline comparison");
      sub.add_option("--threads", opt->threads,
                     "Threads for the simulation (default: every core): the CVA robots and each "
                     "baseline learn in parallel; results.json is the same for every count")
          ->check(CLI::Range(1, 64))
          ->capture_default_str();
      sub.add_flag("!--no-checkpoint", opt->checkpoints,
                   "Write no checkpoint (the run cannot be resumed)");
      sub.add_option(
             "--checkpoint-every", opt->checkpoint.every_sim,
             "Trials between checkpoints inside a simulation phase (0: only between phases)")
          ->check(CLI::NonNegativeNumber)
          ->capture_default_str();
      sub.add_option(
             "--checkpoint-every-real", opt->checkpoint.every_real,
             "Trials between checkpoints inside a real-world phase (0: only between phases)")
          ->check(CLI::NonNegativeNumber)
          ->capture_default_str();
      auto report = std::make_shared<bool>(true);
      sub.add_flag("!--no-report", *report, "Do not write the tables, figures and report.html");
      sub.footer(
          "Example: cvarl run --config configs/paper.toml --seed 1 --out runs/paper\n"
          "After a crash or kill -9: cvarl run --resume runs/paper");
      return [opt, report, config, seed, out, resume, world, baselines] {
        opt->resume = resume->count() > 0;
        if (!opt->resume && out->count() == 0) {
          throw cvarl::InputError("run: --out DIR (a new run) or --resume DIR is required");
        }
        opt->config_given = config->count() > 0;
        opt->seed_given = seed->count() > 0;
        opt->world_given = world->count() > 0;
        opt->baselines_given = baselines->count() > 0;
        opt->checkpoint.kill_at = kill_at_from_env();
        if (opt->resume && cvarl::experiment::run_is_complete(opt->out)) {
          std::fprintf(stderr,
                       "cvarl run: %s is already finished (results.json); nothing to resume\n",
                       opt->out.string().c_str());
          return 0;
        }
        opt->defer_complete = *report && opt->checkpoints;
        int code = cvarl::experiment::run_experiment(*opt);
        if (code == 0 && *report) {
          cvarl::report::write_report(opt->out);
          std::fprintf(stderr, "cvarl run: open %s/report.html\n", opt->out.string().c_str());
        }
        if (code == 0 && opt->defer_complete) {
          cvarl::experiment::complete_checkpoint(opt->out / "checkpoint");
        }
        return code;
      };
    });
}  // namespace
