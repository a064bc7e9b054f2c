// Appends steps to the CSV of `cvarl simulate` (columns: env/feature_columns.h).
// Row t holds the observation at time t (before the action) and the action
// u(t) taken at t, so y(t) and u(t) line up for identification. Numbers are
// written in fixed notation with 6 decimals; visible as 0/1.
#pragma once

#include <span>
#include <string>

#include "cvarl/world/spec.h"
#include "cvarl/world/types.h"

namespace cvarl::env {

class StepCsv {
 public:
  explicit StepCsv(const world::WorldSpec& spec);  // writes the header
  void add_row(int episode, std::int64_t t, std::span<const world::Action> actions,
               std::span<const world::Observation> obs);
  const std::string& text() const { return text_; }
  std::int64_t rows() const { return rows_; }

 private:
  void number(double v);
  std::string text_;
  std::int64_t rows_ = 0;
};

}  // namespace cvarl::env
