// The Slurm engine: one job-array script, sbatch, squeue.
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <sstream>
#include <thread>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/core/progress.h"
#include "sweep_engines.h"

namespace cvarl::app::sweep {

namespace fs = std::filesystem;

namespace {

struct ProgramOutput {
  int code = -1;     // exit code; -1 when it could not be started
  std::string text;  // stdout and stderr
};

// Runs `argv` (found on PATH) and collects what it prints.
ProgramOutput run_program(const std::vector<std::string>& argv) {
  int fds[2];
  if (::pipe(fds) != 0) return {};
  const pid_t pid = ::fork();
  if (pid < 0) return {};
  if (pid == 0) {
    ::close(fds[0]);
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(fds[1], STDERR_FILENO);
    std::vector<char*> args;
    std::vector<std::string> copy = argv;
    for (auto& a : copy) args.push_back(a.data());
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  ProgramOutput out;
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) out.text.append(buf, n);
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  out.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

std::string first_line(std::string s) {
  s = s.substr(0, s.find('\n'));
  return s.empty() ? "no output" : s;
}

// A word for bash: single-quoted.
std::string quoted(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

// Indices as Slurm's --array list: "0-3,7,9-10".
std::string array_list(const std::vector<size_t>& v) {
  std::string o;
  for (size_t i = 0; i < v.size();) {
    size_t j = i;
    while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
    o += (o.empty() ? "" : ",") +
         (i == j ? fmt::format("{}", v[i]) : fmt::format("{}-{}", v[i], v[j]));
    i = j + 1;
  }
  return o;
}

std::string job_script(const fs::path& dir, const Manifest& m, const fs::path& exe) {
  std::string s = "#!/bin/bash\n";
  s += fmt::format(
      "# cvarl sweep: {} tasks, one array task each (sweep.json lists them). Written by\n"
      "# `cvarl sweep --engine slurm`; `cvarl sweep --wait DIR` resubmits the tasks\n"
      "# that end unfinished, and they resume from their checkpoints. A finished\n"
      "# task is never run again.\n",
      m.tasks.size());
  s += "#SBATCH --job-name=cvarl-sweep\n";
  s += fmt::format("#SBATCH --array=0-{}\n", m.tasks.size() - 1);
  if (!m.slurm.partition.empty()) s += fmt::format("#SBATCH --partition={}\n", m.slurm.partition);
  s += fmt::format("#SBATCH --time={}\n", m.slurm.time);
  s += fmt::format("#SBATCH --mem={}\n", m.slurm.mem);
  s += fmt::format("#SBATCH --cpus-per-task={}\n", m.slurm.cpus_per_task);
  s += "#SBATCH --ntasks=1\n";
  s += fmt::format("#SBATCH --output={}\n", (dir / "slurm" / "%A_%a.out").string());
  s += "set -u\n";
  s += fmt::format("cvarl={}\nsweep={}\n", quoted(exe.string()), quoted(dir.string()));
  s += "dirs=(\n";
  for (const TaskEntry& t : m.tasks) s += "  " + quoted(t.dir) + "\n";
  s += ")\nseeds=(\n";
  for (const TaskEntry& t : m.tasks) s += fmt::format("  {}\n", t.seed);
  s += ")\nrun_flags=(";
  for (const std::string& f : m.run_flags) s += " " + quoted(f);
  s += " )\n";
  s += R"SH(i=${SLURM_ARRAY_TASK_ID:?cvarl sweep: not an array task}
dir=$sweep/${dirs[$i]}
state() { echo "$1" >"$dir/task.state.tmp" && mv -f "$dir/task.state.tmp" "$dir/task.state"; }
# One process per task directory, even if a task is submitted twice.
exec 9>"$dir/task.lock"
flock -n 9 || { echo "cvarl sweep: $dir is being run by another job" >&2; exit 0; }
if [ -f "$dir/checkpoint/state.json" ]; then
  args=(run --resume "$dir")
else
  args=(run --config "$dir/task.toml" --seed "${seeds[$i]}" --out "$dir")
fi
state "running slurm ${SLURM_ARRAY_JOB_ID}_$i $(hostname)"
echo "cvarl sweep: array task ${SLURM_ARRAY_JOB_ID}_$i on $(hostname): -q ${args[*]} ${run_flags[*]}" >>"$dir/task.log"
"$cvarl" -q "${args[@]}" "${run_flags[@]}" --threads "${SLURM_CPUS_PER_TASK:-1}" >>"$dir/task.log" 2>&1
code=$?
state "exit $code"
exit $code
)SH";
  return s;
}

bool all_done(const Manifest& m) { return count_state(m, "done") == m.tasks.size(); }

// The tasks to submit: neither done nor in the queue.
std::vector<size_t> to_submit(const Manifest& m) {
  std::vector<size_t> v;
  for (size_t i = 0; i < m.tasks.size(); ++i) {
    const std::string& s = m.tasks[i].state;
    if (s != "done" && s != "running" && s != "queued") v.push_back(i);
  }
  return v;
}

void submit(const fs::path& dir, Manifest& m, const std::vector<size_t>& tasks) {
  const fs::path script = dir / "sweep.sbatch";
  write_file_atomic(script, job_script(fs::absolute(dir), m, cvarl_executable()));
  fs::create_directories(dir / "slurm");
  const std::string array = array_list(tasks);
  const ProgramOutput out =
      run_program({"sbatch", "--parsable", "--array=" + array, script.string()});
  if (out.code == 127 || out.code < 0) {
    throw RunError(
        "sweep: cannot run sbatch (is Slurm installed? bash scripts/slurm-local.sh up "
        "starts one on this machine)");
  }
  // --parsable: "<job id>[;<cluster>]" on the last line.
  std::string line = out.text;
  while (!line.empty() && line.back() == '\n') line.pop_back();
  line = line.substr(line.rfind('\n') == std::string::npos ? 0 : line.rfind('\n') + 1);
  const std::string id = line.substr(0, line.find(';'));
  if (out.code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw RunError("sweep: sbatch failed: " + first_line(out.text));
  }
  m.submissions.push_back({id, array});
  for (size_t i : tasks) m.tasks[i].state = "queued";
  save_manifest(dir, m);
  std::fprintf(stderr, "cvarl sweep: submitted %zu task%s as Slurm job %s (array %s)\n",
               tasks.size(), tasks.size() == 1 ? "" : "s", id.c_str(), array.c_str());
}

}  // namespace

std::optional<ActiveTasks> slurm_active(const Manifest& m) {
  ActiveTasks active;
  for (const Submission& s : m.submissions) {
    const ProgramOutput out = run_program({"squeue", "-h", "-r", "-j", s.job_id, "-o", "%i %T"});
    if (out.code != 0) {
      // A job that left the queue long ago is unknown to squeue.
      if (out.text.find("Invalid job id") != std::string::npos) continue;
      return std::nullopt;
    }
    std::istringstream in(out.text);
    for (std::string id, state; in >> id >> state;) active[id] = state;
  }
  return active;
}

void submit_slurm(const fs::path& dir, Manifest& m) {
  refresh_states(dir, m, slurm_active(m));
  const std::vector<size_t> tasks = to_submit(m);
  if (tasks.empty()) {
    save_manifest(dir, m);
    std::fprintf(stderr, "cvarl sweep: nothing to submit (%zu done, %zu in the queue)\n",
                 count_state(m, "done"), m.tasks.size() - count_state(m, "done"));
    return;
  }
  submit(dir, m, tasks);
}

void wait_slurm(const fs::path& dir, Manifest& m, double poll_seconds, int retries) {
  lock_sweep(dir, "following");
  Progress bar("sweep", static_cast<std::int64_t>(m.tasks.size()), "tasks");
  int resubmitted = 0;
  for (;;) {
    const std::optional<ActiveTasks> active = slurm_active(m);
    refresh_states(dir, m, active);
    save_manifest(dir, m);
    bar.update(static_cast<std::int64_t>(count_state(m, "done")));
    if (all_done(m)) break;
    const bool queue_empty = active && count_state(m, "running") + count_state(m, "queued") == 0;
    if (queue_empty) {
      const std::vector<size_t> tasks = to_submit(m);
      if (resubmitted >= retries) {
        std::string names;
        for (size_t k = 0; k < tasks.size() && k < 3; ++k) {
          const TaskEntry& t = m.tasks[tasks[k]];
          names += fmt::format("{}{} ({}, see {})", k ? ", " : "", t.dir, t.state,
                               (dir / t.dir / "task.log").string());
        }
        throw RunError(fmt::format("sweep: {} task{} did not finish after {} resubmission{}: {}{}",
                                   tasks.size(), tasks.size() == 1 ? "" : "s", retries,
                                   retries == 1 ? "" : "s", names,
                                   tasks.size() > 3 ? ", ..." : ""));
      }
      ++resubmitted;
      std::fprintf(stderr,
                   "cvarl sweep: resubmitting %zu unfinished task%s (resuming from checkpoints)\n",
                   tasks.size(), tasks.size() == 1 ? "" : "s");
      submit(dir, m, tasks);
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_seconds));
  }
  bar.finish();
}

}  // namespace cvarl::app::sweep
