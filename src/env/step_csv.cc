#include "cvarl/env/step_csv.h"

#include <charconv>
#include <cmath>

#include "cvarl/env/feature_columns.h"

namespace cvarl::env {

StepCsv::StepCsv(const world::WorldSpec& spec) {
  const auto cols = csv_columns(spec);
  for (size_t i = 0; i < cols.size(); ++i) {
    if (i > 0) text_ += ',';
    text_ += cols[i];
  }
  text_ += '\n';
}

void StepCsv::number(double v) {
  char buf[64];
  if (std::abs(v) < 5e-7) v = 0.0;  // no "-0.000000"
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 6);
  text_.append(buf, r.ptr);
}

void StepCsv::add_row(int episode, std::int64_t t, std::span<const world::Action> actions,
                      std::span<const world::Observation> obs) {
  text_ += std::to_string(episode);
  text_ += ',';
  text_ += std::to_string(t);
  for (const world::Action& a : actions) {
    text_ += ',';
    text_ += std::to_string(a.v);
    text_ += ',';
    text_ += std::to_string(a.phi);
  }
  for (const world::Observation& o : obs) {
    for (const world::Features& f : o.targets) {
      for (int k = 0; k < f.size(); ++k) {
        text_ += ',';
        number(f.v[k]);
      }
      text_ += f.visible ? ",1" : ",0";
    }
  }
  text_ += '\n';
  ++rows_;
}

}  // namespace cvarl::env
