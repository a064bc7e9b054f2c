// `cvarl sweep`: seeds x grid points of a config as `cvarl run` tasks, on
// this machine's cores or as a Slurm job array (docs/sweeps.md).
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "command.h"
#include "cvarl/core/error.h"
#include "cvarl/core/printable.h"
#include "sweep_engines.h"
#include "sweep_plan.h"
#include "sweep_summary.h"

namespace {

namespace fs = std::filesystem;
using namespace cvarl::app::sweep;

struct SweepArgs {
  Request request;
  std::string out, engine = "local", world, status, wait, summarize;
  bool no_baselines = false, no_report = false, dry_run = false;
  int checkpoint_every = -1, checkpoint_every_real = -1;
  int jobs = 0;
  SlurmOptions slurm;
  double poll = 10;
  int retries = 2;
};

// Slurm's own syntax, checked for the characters only (one line, no
// blanks): sbatch names a bad value itself.
CLI::Validator slurm_word(const char* what, const char* chars) {
  return CLI::Validator(
      [what, chars](std::string& v) -> std::string {
        if (v.empty() || v.find_first_not_of(chars) != std::string::npos) {
          return std::string("expected ") + what + ", got '" + cvarl::printable(v) + "'";
        }
        return "";
      },
      what);
}

void print_summary(const fs::path& dir, const Manifest& m) {
  const fs::path file = write_sweep_summary(dir, m);
  std::fprintf(stderr, "cvarl sweep: wrote %s\n", file.string().c_str());
}

int new_sweep(const SweepArgs& a, bool wait) {
  Request r = a.request;
  if (!a.world.empty()) r.run_flags.insert(r.run_flags.end(), {"--world", a.world});
  if (a.no_baselines) r.run_flags.push_back("--no-baselines");
  if (a.no_report) r.run_flags.push_back("--no-report");
  if (a.checkpoint_every >= 0) {
    r.run_flags.insert(r.run_flags.end(),
                       {"--checkpoint-every", std::to_string(a.checkpoint_every)});
  }
  if (a.checkpoint_every_real >= 0) {
    r.run_flags.insert(r.run_flags.end(),
                       {"--checkpoint-every-real", std::to_string(a.checkpoint_every_real)});
  }
  const Plan plan = make_plan(r);  // every check before anything is written
  if (a.dry_run) {
    for (const Task& t : plan.tasks) {
      const std::string& label = plan.points[t.point].label;
      std::printf("%s\t%llu\t%s\n", t.dir.c_str(), static_cast<unsigned long long>(t.seed),
                  label.c_str());
    }
    return 0;
  }
  const fs::path dir = a.out;
  Manifest m = prepare_sweep_dir(dir, plan);
  m.engine = a.engine;
  if (a.engine == "local") {
    run_local(dir, m, a.jobs);
    print_summary(dir, m);
    return 0;
  }
  m.slurm = a.slurm;
  submit_slurm(dir, m);
  if (wait) {
    wait_slurm(dir, m, a.poll, a.retries);
    print_summary(dir, m);
  }
  return 0;
}

cvarl::app::Command kSweep(
    "sweep", "Seeds x grid points of a config as `cvarl run` tasks, locally or on Slurm",
    [](CLI::App& sub) {
      auto a = std::make_shared<SweepArgs>();
      a->request.config = CVARL_SOURCE_DIR "/configs/paper.toml";
      auto* config = sub.add_option("--config", a->request.config, "Experiment config (TOML)")
                         ->check(CLI::ExistingFile);
      auto* seeds =
          sub.add_option("--seeds", a->request.seeds, "Seeds of every point: 1-16, 7 or 1-4,9");
      auto* set = sub.add_option("--set", a->request.sets,
                                 "table.key=value: a TOML value set in every task's config");
      auto* grid = sub.add_option(
          "--grid", a->request.grids,
          "table.key=v1,v2,...: one point per value (TOML values); several --grid multiply");
      auto* out = sub.add_option("--out", a->out, "Sweep directory to write (or to continue)");
      sub.add_option("--engine", a->engine, "local: this machine's cores; slurm: a job array")
          ->check(CLI::IsMember({"local", "slurm"}))
          ->capture_default_str();
      sub.add_option("--world", a->world, "Every task's cvarl run --world (sim or both)")
          ->check(CLI::IsMember({"sim", "both"}));
      sub.add_flag("--no-baselines", a->no_baselines, "Every task's cvarl run --no-baselines");
      sub.add_flag("--no-report", a->no_report, "Every task's cvarl run --no-report");
      sub.add_option("--checkpoint-every", a->checkpoint_every,
                     "Every task's cvarl run --checkpoint-every")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--checkpoint-every-real", a->checkpoint_every_real,
                     "Every task's cvarl run --checkpoint-every-real")
          ->check(CLI::NonNegativeNumber);
      sub.add_flag("--dry-run", a->dry_run,
                   "Check every config and print the tasks (run directory, seed, point); write "
                   "and run nothing");
      sub.add_option("--jobs", a->jobs, "Local engine: tasks at a time (default: one per core)")
          ->check(CLI::Range(1, 64));
      sub.add_option("--partition", a->slurm.partition, "Slurm partition (default: the cluster's)")
          ->check(slurm_word("a partition name",
                             "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.,-"));
      sub.add_option("--time", a->slurm.time, "Slurm time limit per task")
          ->check(slurm_word("a Slurm time like 0:30:00", "0123456789:-"))
          ->capture_default_str();
      sub.add_option("--mem", a->slurm.mem, "Slurm memory per task")
          ->check(slurm_word("a Slurm size like 1G or 800M", "0123456789KMGT"))
          ->capture_default_str();
      sub.add_option("--cpus-per-task", a->slurm.cpus_per_task,
                     "Slurm CPUs per task (the task's cvarl run --threads)")
          ->check(CLI::Range(1, 64))
          ->capture_default_str();
      auto* status = sub.add_option("--status", a->status, "Print the state of every task of DIR");
      auto* wait = sub.add_option("--wait", a->wait,
                                  "Follow the Slurm sweep in DIR (or the one just submitted) "
                                  "until it is done, resubmitting killed or failed tasks; "
                                  "then write DIR/summary.md")
                       ->expected(0, 1);
      auto* summarize =
          sub.add_option("--summarize", a->summarize, "Write DIR/summary.md of a finished sweep");
      sub.add_option("--poll", a->poll, "--wait: seconds between looks at the queue")
          ->check(CLI::Range(0.1, 3600.0))
          ->capture_default_str();
      sub.add_option("--retries", a->retries,
                     "--wait: resubmissions of unfinished tasks before giving up")
          ->check(CLI::Range(0, 100))
          ->capture_default_str();
      status->excludes(out)->excludes(summarize)->excludes(wait);
      summarize->excludes(out)->excludes(wait);
      sub.footer(
          "Each task is `cvarl run --config DIR/<point>/seed<S>/task.toml --seed S --out\n"
          "DIR/<point>/seed<S>` (DIR/seed<S> without --grid); DIR/sweep.json lists them.\n"
          "Started again, a sweep skips its finished tasks and resumes the others.\n"
          "Example: cvarl sweep --config configs/paper.toml --seeds 1-24 --out runs/t2\n"
          "         cvarl sweep --seeds 1-8 --grid learn.lambda=0,0.9 --engine slurm --out runs/l\n"
          "         cvarl sweep --wait runs/l");
      return [a, config, seeds, set, grid, out, status, wait, summarize] {
        if (status->count() > 0) {
          Manifest m = load_manifest(a->status);
          const auto active =
              m.submissions.empty() ? std::optional<ActiveTasks>(ActiveTasks{}) : slurm_active(m);
          refresh_states(a->status, m, active);
          const std::string text = status_text(a->status, m);
          std::fwrite(text.data(), 1, text.size(), stdout);
          return 0;
        }
        if (summarize->count() > 0) {
          print_summary(a->summarize, load_manifest(a->summarize));
          return 0;
        }
        if (out->count() == 0) {
          if (wait->count() > 0 && !a->wait.empty()) {
            if (config->count() + seeds->count() + set->count() + grid->count() > 0) {
              throw cvarl::InputError("sweep: --wait DIR follows a sweep; its plan is in DIR");
            }
            Manifest m = load_manifest(a->wait);
            if (m.engine != "slurm") {
              throw cvarl::InputError(a->wait + ": a " + m.engine +
                                      " sweep; run the same cvarl sweep again to continue it");
            }
            wait_slurm(a->wait, m, a->poll, a->retries);
            print_summary(a->wait, m);
            return 0;
          }
          throw cvarl::InputError(
              "sweep: --out DIR (a sweep to run), --status DIR, --wait DIR or --summarize DIR is "
              "required");
        }
        if (seeds->count() == 0) throw cvarl::InputError("sweep: --seeds is required");
        if (wait->count() > 0 && !a->wait.empty()) {
          throw cvarl::InputError("sweep: --wait takes no DIR with --out (it follows --out)");
        }
        return new_sweep(*a, wait->count() > 0);
      };
    });

}  // namespace
