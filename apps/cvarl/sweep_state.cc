// Task states from the run directories, the sweep lock, --status.
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/error.h"
#include "cvarl/experiment/checkpoint.h"
#include "sweep_engines.h"

namespace cvarl::app::sweep {

namespace fs = std::filesystem;

namespace {

// The words of DIR/task.state ("running slurm 12_3", "exit 1").
std::vector<std::string> state_words(const fs::path& task_dir) {
  std::ifstream in(task_dir / "task.state");
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// Read-only: experiment::run_is_complete opens the checkpoint to resume it,
// which removes the temporaries of a run that may still be writing them.
bool finished(const fs::path& task_dir) {
  if (!fs::is_regular_file(task_dir / "results.json")) return false;
  const fs::path state = task_dir / "checkpoint" / "state.json";
  if (!experiment::Checkpoint::exists(task_dir / "checkpoint")) return true;
  try {
    const nlohmann::json j = nlohmann::json::parse(read_text_file(state));
    return j.is_object() && j.value("complete", false) == true;
  } catch (const std::exception&) {
    return false;  // a damaged checkpoint: not finished, and --resume says why
  }
}

std::string task_state(const fs::path& task_dir, const std::optional<ActiveTasks>& active,
                       const std::string& array_id) {
  if (finished(task_dir)) return "done";
  const auto words = state_words(task_dir);
  if (active) {
    const auto it = active->find(array_id);
    if (it != active->end()) {
      if (it->second == "PENDING" || it->second == "CONFIGURING") return "queued";
      return "running";
    }
  } else if (!words.empty() && words[0] == "running" && words.size() >= 3 && words[1] == "slurm") {
    return "running";  // squeue could not say: take the task's word for it
  }
  if (words.size() == 3 && words[0] == "running" && words[1] == "local") {
    const long pid = std::strtol(words[2].c_str(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) == 0) return "running";
  }
  if (words.size() == 2 && words[0] == "exit" && words[1] != "0") return "failed";
  if (!words.empty() || experiment::Checkpoint::exists(task_dir / "checkpoint")) {
    return "interrupted";
  }
  return "pending";
}

}  // namespace

void refresh_states(const fs::path& dir, Manifest& m, const std::optional<ActiveTasks>& active) {
  // Slurm: the array task that ran a sweep task last is its index in the
  // latest submission that held it.
  std::vector<std::string> array_ids(m.tasks.size());
  for (const Submission& s : m.submissions) {
    for (size_t i : array_indices(s.array, m.tasks.size()).value_or(std::vector<size_t>{})) {
      array_ids[i] = s.job_id + "_" + std::to_string(i);
    }
  }
  for (size_t i = 0; i < m.tasks.size(); ++i) {
    m.tasks[i].state = task_state(dir / m.tasks[i].dir, active, array_ids[i]);
  }
}

std::size_t count_state(const Manifest& m, const std::string& state) {
  std::size_t n = 0;
  for (const TaskEntry& t : m.tasks) n += t.state == state ? 1 : 0;
  return n;
}

std::string status_text(const fs::path& dir, const Manifest& m) {
  std::string jobs;
  for (const Submission& s : m.submissions) jobs += (jobs.empty() ? "" : ", ") + s.job_id;
  std::string o = fmt::format("{}: {} tasks ({} engine{}):", dir.string(), m.tasks.size(), m.engine,
                              jobs.empty() ? "" : ", Slurm jobs " + jobs);
  bool first = true;
  for (const char* s : {"done", "running", "queued", "interrupted", "failed", "pending"}) {
    const size_t n = count_state(m, s);
    if (n == 0) continue;
    o += fmt::format("{} {} {}", first ? "" : ",", n, s);
    first = false;
  }
  o += "\n\n| task | seed | state | run directory |\n|---|---|---|---|\n";
  for (size_t i = 0; i < m.tasks.size(); ++i) {
    o += fmt::format("| {} | {} | {} | {} |\n", i, m.tasks[i].seed, m.tasks[i].state,
                     m.tasks[i].dir);
  }
  return o;
}

void lock_sweep(const fs::path& dir, const std::string& what) {
  static std::set<std::string> held;  // a second flock of this process would fail
  const std::string key = fs::weakly_canonical(dir).string();
  if (held.count(key) > 0) return;
  // Not close-on-exec: the tasks it starts hold the lock until they end.
  const int fd = ::open((dir / "sweep.lock").c_str(), O_WRONLY | O_CREAT, 0644);
  if (fd < 0) throw InputError(fmt::format("{}: cannot create sweep.lock", dir.string()));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    throw InputError(
        fmt::format("{}: another cvarl sweep (or a task it started) is {} it", dir.string(), what));
  }
  held.insert(key);
}

fs::path cvarl_executable() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw RunError("cannot find the running program (/proc/self/exe): " + ec.message());
  return exe;
}

}  // namespace cvarl::app::sweep
