// no_checkpoint(): the StepStore that keeps nothing.
#include "cvarl/experiment/step_store.h"

#include <stdexcept>

namespace cvarl::experiment {

namespace {

class NoCheckpoint final : public StepStore {
 public:
  bool keeps() const override { return false; }
  int every_sim() const override { return 0; }
  int every_real() const override { return 0; }
  bool finished(const std::string&) const override { return false; }
  nlohmann::json load(const std::string& step) const override {
    throw std::logic_error("no_checkpoint: step " + step + " was never finished");
  }
  void finish(const std::string&, const nlohmann::json&) override {}
  nlohmann::json partial(const std::string&) const override { return nullptr; }
  void save_partial(const std::string&, nlohmann::json) override {}
  std::string source_of(const std::string& step) const override { return "step " + step; }
  std::string write_records(const std::string& name, const std::vector<TrialRecord>&, size_t,
                            size_t) override {
    return name;
  }
  void read_records(const std::string& name, std::vector<TrialRecord>&) const override {
    throw std::logic_error("no_checkpoint: no records " + name);
  }
};

}  // namespace

StepStore& no_checkpoint() {
  static NoCheckpoint store;
  return store;
}

}  // namespace cvarl::experiment
