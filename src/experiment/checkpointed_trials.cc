// The checkpointed trial loop: run_trials as a named step of the run,
// restored from its payload when finished, continued from its last saved
// trial when in progress, saved every few trials and at its end.
#include "cvarl/experiment/checkpointed_trials.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "cvarl/core/json_reader.h"
#include "cvarl/experiment/agent_payload.h"
#include "cvarl/experiment/checkpoint_json.h"
#include "experiment/checkpoint_errors.h"

namespace cvarl::experiment {

using internal::damaged;
using nlohmann::json;

std::vector<TrialOutcome> checkpointed_trials(StepStore& store, const std::string& step,
                                              const std::function<env::Env&()>& env,
                                              const world::WorldSpec& spec, Team& team,
                                              const std::vector<Behaviour>& behaviour,
                                              TrialOptions opt, int every,
                                              std::vector<TrialRecord>* record, int keep_records) {
  if (!store.keeps()) return run_trials(env(), team, behaviour, opt, record);
  if (record != nullptr && !record->empty()) {
    throw std::logic_error("checkpointed_trials: the record must start empty");
  }
  std::vector<size_t> learners;
  for (size_t i = 0; i < behaviour.size() && i < team.agents.size(); ++i) {
    if (behaviour[i] == Behaviour::Learn && team.agents[i]) learners.push_back(i);
  }
  const size_t keep =
      keep_records < 0 ? std::numeric_limits<size_t>::max() : static_cast<size_t>(keep_records);
  const std::string where = store.source_of(step);
  std::vector<std::string> chunks;
  size_t saved = 0;  // recorded trials [0, saved) are in `chunks`

  auto restore = [&](const json& p) {
    std::vector<TrialOutcome> out = outcomes_from_json(cvarl::member(p, where, "outcomes"), where);
    if (static_cast<int>(out.size()) > opt.trials) {
      damaged(where, fmt::format("{} outcomes for a phase of {} trials", out.size(), opt.trials));
    }
    const json& agents = cvarl::member(p, where, "agents");
    for (size_t r : learners) {
      if (!agents.is_object() || !agents.contains(std::to_string(r))) {
        damaged(where, fmt::format("key 'agents': no agent of robot {}, which learns in it", r));
      }
    }
    restore_agents(agents, spec, team, where);
    const json& names = cvarl::member(p, where, "records");
    if (!names.is_array()) damaged(where, "key 'records': expected an array");
    for (size_t k = 0; k < names.size(); ++k) {
      chunks.push_back(cvarl::string_in(names[k], where, fmt::format("records[{}]", k)));
      if (record != nullptr && keep > 0) store.read_records(chunks.back(), *record);
    }
    saved = static_cast<size_t>(cvarl::integer_in(cvarl::member(p, where, "saved_records"), where,
                                                  "saved_records", 0, opt.trials));
    if (record != nullptr && keep > 0 &&
        (record->size() != saved || saved != std::min(out.size(), keep))) {
      damaged(where, fmt::format("{} recorded trials for {} outcomes", record->size(), out.size()));
    }
    return out;
  };
  if (store.finished(step)) return restore(store.load(step));

  auto payload = [&](const std::vector<TrialOutcome>& o) {
    if (record != nullptr) {
      const size_t upto = std::min(record->size(), keep);
      if (upto > saved) {
        chunks.push_back(
            store.write_records(fmt::format("{}.{}-{}", step, saved, upto), *record, saved, upto));
        saved = upto;
      }
    }
    return json{{"trials", o.size()},
                {"outcomes", outcomes_to_json(o)},
                {"agents", agents_to_json(team, learners)},
                {"records", chunks},
                {"saved_records", saved}};
  };
  std::vector<TrialOutcome> prior;
  if (const json p = store.partial(step); !p.is_null()) {
    prior = restore(p);
    opt.resume = &prior;
  }
  const int total = opt.trials;
  opt.after_trial = [&](int done, const std::vector<TrialOutcome>& o) {
    if (every > 0 && done < total && done % every == 0) store.save_partial(step, payload(o));
  };
  std::vector<TrialOutcome> out = static_cast<int>(prior.size()) < total
                                      ? run_trials(env(), team, behaviour, opt, record)
                                      : prior;
  store.finish(step, payload(out));
  return out;
}

}  // namespace cvarl::experiment
