// The checkpoint store: DIR/checkpoint/'s manifest (state.json), the
// finished steps' payloads (steps/) and the recorded trials (records/),
// each written to a temporary and renamed, the manifest last.
#include "cvarl/experiment/checkpoint.h"

#include <fmt/format.h>

#include <algorithm>
#include <csignal>
#include <limits>

#include "cvarl/core/atomic_file.h"
#include "cvarl/core/json_reader.h"
#include "experiment/checkpoint_errors.h"

namespace cvarl::experiment {

namespace fs = std::filesystem;
using internal::damaged;
using internal::int_from;
using nlohmann::json;

namespace {

constexpr const char* kFormat = "cvarl.checkpoint";
constexpr const char* kStepFormat = "cvarl.checkpoint_step";

std::string step_file_name(const std::string& step) { return step + ".json"; }

void remove_temporaries(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    if (it->is_regular_file(ec) &&
        it->path().filename().string().find(".tmp.") != std::string::npos) {
      fs::remove(it->path(), ec);
    }
  }
}

void make_dir(const fs::path& p) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec || !fs::is_directory(p)) {
    throw InputError(
        fmt::format("{}: cannot create the checkpoint directory: {}", p.string(), ec.message()));
  }
}

}  // namespace

bool Checkpoint::exists(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "state.json", ec);
}

std::unique_ptr<Checkpoint> Checkpoint::create(const fs::path& dir, json identity,
                                               CheckpointOptions options) {
  std::error_code ec;
  fs::remove_all(dir, ec);
  if (ec)
    throw InputError(
        fmt::format("{}: cannot remove the old checkpoint: {}", dir.string(), ec.message()));
  make_dir(dir / "steps");
  make_dir(dir / "records");
  std::unique_ptr<Checkpoint> ck(new Checkpoint());
  ck->dir_ = dir;
  ck->identity_ = std::move(identity);
  ck->options_ = options;
  ck->commit();
  return ck;
}

bool Checkpoint::complete_at(const fs::path& dir) {
  if (!exists(dir)) return false;
  const fs::path file = dir / "state.json";
  const std::string where = file.string();
  const json m = cvarl::parse_json(read_text_file(file), where);
  cvarl::expect_format(m, where, kFormat, kManifestVersion);
  const json& complete = cvarl::member(m, where, "complete");
  if (!complete.is_boolean()) damaged(where, "key 'complete': expected true or false");
  return complete.get<bool>();
}

std::unique_ptr<Checkpoint> Checkpoint::open(const fs::path& dir, CheckpointOptions options) {
  const fs::path file = dir / "state.json";
  const std::string where = file.string();
  if (!exists(dir)) throw InputError(where + ": no checkpoint to resume");
  json m = cvarl::parse_json(read_text_file(file), where);
  cvarl::expect_format(m, where, kFormat, kManifestVersion);
  std::unique_ptr<Checkpoint> ck(new Checkpoint());
  std::error_code ec;
  ck->dir_ = dir;
  ck->options_ = options;
  ck->identity_ = cvarl::member(m, where, "identity");
  if (!ck->identity_.is_object()) damaged(where, "key 'identity': expected an object");
  const json& complete = cvarl::member(m, where, "complete");
  if (!complete.is_boolean()) damaged(where, "key 'complete': expected true or false");
  ck->complete_ = complete.get<bool>();
  ck->total_written_ = int_from(cvarl::member(m, where, "checkpoints"), where, "checkpoints");
  const json& finished = cvarl::member(m, where, "finished");
  if (!finished.is_array()) damaged(where, "key 'finished': expected an array");
  for (size_t k = 0; k < finished.size(); ++k) {
    ck->finished_.push_back(cvarl::string_in(finished[k], where, fmt::format("finished[{}]", k)));
  }
  ck->partial_ = cvarl::member(m, where, "partial");
  if (!ck->partial_.is_null()) {
    cvarl::string_in(cvarl::member(ck->partial_, where + ": partial", "step"), where,
                     "partial.step");
    if (!cvarl::member(ck->partial_, where + ": partial", "payload").is_object()) {
      damaged(where, "key 'partial.payload': expected an object");
    }
  }
  const json& history = cvarl::member(m, where, "history");
  if (!history.is_array()) damaged(where, "key 'history': expected an array");
  for (size_t k = 0; k < history.size(); ++k) {
    const std::string w = fmt::format("{}: history[{}]", where, k);
    Progress::Record rec;
    rec.label = cvarl::string_in(cvarl::member(history[k], w, "label"), w, "label");
    rec.unit = cvarl::string_in(cvarl::member(history[k], w, "unit"), w, "unit");
    rec.done = cvarl::integer_in(cvarl::member(history[k], w, "done"), w, "done", 0,
                                 std::numeric_limits<long long>::max());
    rec.seconds = cvarl::finite_number(cvarl::member(history[k], w, "seconds"), w, "seconds");
    ck->earlier_history_.push_back(rec);
  }
  ck->history_ = history;
  ck->resumed_steps_ = static_cast<int>(ck->finished_.size());
  if (!ck->partial_.is_null()) ck->resumed_partial_ = ck->partial_["step"].get<std::string>();
  if (!ck->complete_) {
    remove_temporaries(dir);
    make_dir(dir / "steps");
    make_dir(dir / "records");
  } else if (fs::exists(dir / "steps", ec) || fs::exists(dir / "records", ec)) {
    // Killed while complete() was removing them.
    fs::remove_all(dir / "steps", ec);
    fs::remove_all(dir / "records", ec);
    remove_temporaries(dir);
  }
  return ck;
}

bool Checkpoint::finished(const std::string& step) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& s : finished_) {
    if (s == step) return true;
  }
  return false;
}

json Checkpoint::load(const std::string& step) const {
  const fs::path file = dir_ / "steps" / step_file_name(step);
  const std::string where = file.string();
  json j = cvarl::parse_json(read_text_file(file), where);
  cvarl::expect_format(j, where, kStepFormat, kStepVersion);
  if (cvarl::string_in(cvarl::member(j, where, "step"), where, "step") != step) {
    damaged(where, "key 'step': expected \"" + step + "\"");
  }
  return cvarl::member(j, where, "payload");
}

void Checkpoint::finish(const std::string& step, const json& payload) {
  const json j = {
      {"format", kStepFormat}, {"version", kStepVersion}, {"step", step}, {"payload", payload}};
  write_file_atomic(dir_ / "steps" / step_file_name(step), j.dump() + "\n");
  std::lock_guard<std::mutex> lock(mutex_);
  if (std::find(finished_.begin(), finished_.end(), step) == finished_.end()) {
    finished_.push_back(step);
  }
  // (another thread's step in progress stays in the manifest)
  if (!partial_.is_null() && partial_["step"] == step) partial_ = nullptr;
  commit();
}

json Checkpoint::partial(const std::string& step) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (partial_.is_null() || partial_["step"] != step) return nullptr;
  return partial_["payload"];
}

std::string Checkpoint::source_of(const std::string& step) const {
  if (finished(step)) return (dir_ / "steps" / step_file_name(step)).string();
  return (dir_ / "state.json").string() + ": partial step " + step;
}

void Checkpoint::save_partial(const std::string& step, json payload) {
  std::lock_guard<std::mutex> lock(mutex_);
  partial_ = {{"step", step}, {"payload", std::move(payload)}};
  commit();
}

std::string Checkpoint::write_records(const std::string& name,
                                      const std::vector<TrialRecord>& trials, size_t from,
                                      size_t to) {
  write_file_atomic(dir_ / "records" / (name + ".bin"), encode_trials(trials, from, to));
  return name;
}

void Checkpoint::read_records(const std::string& name, std::vector<TrialRecord>& out) const {
  const fs::path file = dir_ / "records" / (name + ".bin");
  decode_trials(read_text_file(file), file.string(), out);
}

void Checkpoint::commit() {
  if (!complete_) {
    // Every bar of the processes before this one and of this one so far;
    // the complete manifest keeps the last checkpoint's.
    history_ = json::array();
    auto add = [&](const Progress::Record& r) {
      history_.push_back(
          {{"label", r.label}, {"unit", r.unit}, {"done", r.done}, {"seconds", r.seconds}});
    };
    for (const auto& r : earlier_history_) add(r);
    for (const auto& r : Progress::history()) add(r);
  }
  const json m = {{"format", kFormat},
                  {"version", kManifestVersion},
                  {"identity", identity_},
                  {"complete", complete_},
                  {"checkpoints", complete_ ? total_written_ : total_written_ + 1},
                  {"finished", finished_},
                  {"partial", partial_},
                  {"history", history_}};
  write_file_atomic(dir_ / "state.json", m.dump() + "\n");
  if (complete_) return;
  ++total_written_;
  ++written_;
  if (options_.kill_at > 0 && written_ == options_.kill_at) std::raise(SIGKILL);
  if (options_.stop_after > 0 && written_ == options_.stop_after) throw CheckpointStop();
}

void Checkpoint::complete() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (complete_) return;
  complete_ = true;
  partial_ = nullptr;
  commit();
  std::error_code ec;
  fs::remove_all(dir_ / "steps", ec);
  fs::remove_all(dir_ / "records", ec);
  remove_temporaries(dir_);
}

void complete_checkpoint(const fs::path& dir) {
  if (!Checkpoint::exists(dir)) return;
  Checkpoint::open(dir, {})->complete();
}

}  // namespace cvarl::experiment
