// The local engine: the tasks as child processes of this program.
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <map>
#include <thread>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/core/progress.h"
#include "cvarl/experiment/checkpoint.h"
#include "sweep_engines.h"

namespace cvarl::app::sweep {

namespace fs = std::filesystem;

namespace {

// The children alive, for the signal handler: a SIGINT or SIGTERM to the
// sweep ends its tasks too (they resume on the next run of the sweep).
constexpr int kMaxChildren = 64;
volatile sig_atomic_t g_children[kMaxChildren];

void forward_and_exit(int sig) {
  for (int i = 0; i < kMaxChildren; ++i) {
    if (g_children[i] > 0) ::kill(static_cast<pid_t>(g_children[i]), SIGTERM);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void remember(pid_t pid, pid_t replace) {
  for (int i = 0; i < kMaxChildren; ++i) {
    if (g_children[i] == replace) {
      g_children[i] = pid;
      return;
    }
  }
}

// `cvarl -q run ...` of task i: a new run, or --resume from its checkpoint.
std::vector<std::string> task_args(const fs::path& dir, const Manifest& m, size_t i, int threads) {
  const fs::path task_dir = dir / m.tasks[i].dir;
  std::vector<std::string> args = {"-q", "run"};
  if (experiment::Checkpoint::exists(task_dir / "checkpoint")) {
    args.insert(args.end(), {"--resume", task_dir.string()});
  } else {
    args.insert(args.end(), {"--config", (task_dir / kTaskConfig).string(), "--seed",
                             std::to_string(m.tasks[i].seed), "--out", task_dir.string()});
  }
  args.insert(args.end(), m.run_flags.begin(), m.run_flags.end());
  args.insert(args.end(), {"--threads", std::to_string(threads)});
  return args;
}

pid_t start_task(const fs::path& exe, const fs::path& task_dir, std::vector<std::string> args) {
  std::vector<char*> argv;
  std::string program = exe.string();
  argv.push_back(program.data());
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = (task_dir / "task.log").string();
  const pid_t pid = ::fork();
  if (pid < 0) throw RunError(std::string("sweep: cannot start a task: fork failed"));
  if (pid == 0) {
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::close(fd);
    }
    std::string line = "cvarl sweep:";
    for (const std::string& a : args) line += " " + a;
    line += "\n";
    if (::write(STDERR_FILENO, line.data(), line.size()) < 0) ::_exit(127);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  write_file_atomic(task_dir / "task.state", fmt::format("running local {}\n", pid));
  return pid;
}

}  // namespace

void run_local(const fs::path& dir, Manifest& m, int jobs) {
  lock_sweep(dir, "running");
  const fs::path exe = cvarl_executable();
  refresh_states(dir, m);
  std::vector<size_t> todo;
  for (size_t i = 0; i < m.tasks.size(); ++i) {
    if (m.tasks[i].state != "done") todo.push_back(i);
  }
  const int cores = static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 64u));
  if (jobs <= 0) jobs = cores;
  jobs = std::clamp(jobs, 1, std::max(1, static_cast<int>(todo.size())));
  jobs = std::min(jobs, kMaxChildren);
  const int threads = std::max(1, cores / jobs);
  std::fprintf(stderr,
               "cvarl sweep: %zu tasks, %zu done; running %zu, %d at a time (%d thread%s each)\n",
               m.tasks.size(), m.tasks.size() - todo.size(), todo.size(), jobs, threads,
               threads == 1 ? "" : "s");
  save_manifest(dir, m);

  for (auto& c : g_children) c = 0;
  std::signal(SIGINT, forward_and_exit);
  std::signal(SIGTERM, forward_and_exit);
  Progress bar("sweep", static_cast<std::int64_t>(m.tasks.size()), "tasks");
  bar.update(static_cast<std::int64_t>(count_state(m, "done")));
  std::map<pid_t, size_t> running;
  size_t next = 0;
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < jobs) {
      const size_t i = todo[next++];
      const pid_t pid = start_task(exe, dir / m.tasks[i].dir, task_args(dir, m, i, threads));
      remember(pid, 0);
      running[pid] = i;
      m.tasks[i].state = "running";
    }
    save_manifest(dir, m);
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    remember(0, pid);
    const size_t i = it->second;
    running.erase(it);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    write_file_atomic(dir / m.tasks[i].dir / "task.state", fmt::format("exit {}\n", code));
    refresh_states(dir, m);
    for (const auto& [p, k] : running) m.tasks[k].state = "running";
    bar.update(static_cast<std::int64_t>(count_state(m, "done")));
  }
  bar.finish();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  save_manifest(dir, m);
  std::string failed;
  size_t n = 0;
  for (const TaskEntry& t : m.tasks) {
    if (t.state == "done") continue;
    if (n++ < 3)
      failed += fmt::format("{}{} (see {})", failed.empty() ? "" : ", ", t.dir,
                            (dir / t.dir / "task.log").string());
  }
  if (n > 0) {
    throw RunError(fmt::format("sweep: {} of {} tasks did not finish: {}{}", n, m.tasks.size(),
                               failed, n > 3 ? ", ..." : ""));
  }
}

}  // namespace cvarl::app::sweep
