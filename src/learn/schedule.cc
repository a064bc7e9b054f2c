#include "cvarl/learn/schedule.h"

#include <algorithm>
#include <cmath>

#include "cvarl/core/error.h"
#include "cvarl/core/json_reader.h"
#include "cvarl/core/printable.h"

namespace cvarl::learn {

namespace {

const char* kind_name(LearningRateSchedule::Kind k) {
  switch (k) {
    case LearningRateSchedule::Kind::kConstant:
      return "constant";
    case LearningRateSchedule::Kind::kVisitCount:
      return "visit_count";
    case LearningRateSchedule::Kind::kGlobalDecay:
      return "global_decay";
  }
  return "visit_count";
}

// Views, not strings: explorers validate on every construction, and the
// message is built only when it is thrown.
void check(bool ok, std::string_view where, std::string_view key, std::string_view what) {
  if (!ok) {
    throw InputError(std::string(where) + ": key '" + std::string(key) + "': " + std::string(what));
  }
}

}  // namespace

double LearningRateSchedule::alpha(std::uint32_t n, std::int64_t t) const {
  switch (kind) {
    case Kind::kConstant:
      return alpha0;
    case Kind::kVisitCount:
      return std::max(alpha_min, alpha0 / std::pow(1.0 + static_cast<double>(n), exponent));
    case Kind::kGlobalDecay:
      return std::max(alpha_min,
                      alpha0 / std::pow(1.0 + static_cast<double>(t) / half_life, exponent));
  }
  return alpha0;
}

AlphaTable::AlphaTable(const LearningRateSchedule& schedule) : schedule_(schedule) {
  using Kind = LearningRateSchedule::Kind;
  if (schedule.kind != Kind::kVisitCount || schedule.alpha_min <= 0.0) return;
  constexpr std::uint32_t kMaxEntries = 1u << 16;
  // A raw value below alpha_min by this relative margin stays below it for
  // every larger n: pow is monotone up to an ulp or so, far inside 1e-9.
  const double below = schedule.alpha_min * (1.0 - 1e-9);
  for (std::uint32_t n = 0; n < kMaxEntries; ++n) {
    const double raw = schedule.alpha0 / std::pow(1.0 + static_cast<double>(n), schedule.exponent);
    if (raw < below) {
      floored_ = true;
      return;
    }
    table_.push_back(schedule.alpha(n, 0));
  }
  table_.clear();
}

void LearningRateSchedule::validate(std::string_view where) const {
  check(alpha0 > 0.0 && alpha0 <= 1.0, where, "alpha0", "must be in (0, 1]");
  check(exponent > 0.0 && std::isfinite(exponent), where, "exponent", "must be > 0");
  check(alpha_min >= 0.0 && alpha_min <= alpha0, where, "alpha_min", "must be in [0, alpha0]");
  check(half_life > 0.0 && std::isfinite(half_life), where, "half_life", "must be > 0");
}

nlohmann::json LearningRateSchedule::to_json() const {
  return {{"kind", kind_name(kind)},
          {"alpha0", alpha0},
          {"exponent", exponent},
          {"alpha_min", alpha_min},
          {"half_life", half_life}};
}

LearningRateSchedule LearningRateSchedule::from_json(const nlohmann::json& j,
                                                     const std::string& where) {
  LearningRateSchedule s;
  std::string k = string_in(member(j, where, "kind"), where, "kind");
  if (k == "constant") {
    s.kind = Kind::kConstant;
  } else if (k == "visit_count") {
    s.kind = Kind::kVisitCount;
  } else if (k == "global_decay") {
    s.kind = Kind::kGlobalDecay;
  } else {
    throw InputError(where + ": key 'kind': unknown learning-rate schedule \"" + printable(k) +
                     "\" (constant, visit_count, global_decay)");
  }
  s.alpha0 = finite_number(member(j, where, "alpha0"), where, "alpha0");
  s.exponent = finite_number(member(j, where, "exponent"), where, "exponent");
  s.alpha_min = finite_number(member(j, where, "alpha_min"), where, "alpha_min");
  s.half_life = finite_number(member(j, where, "half_life"), where, "half_life");
  s.validate(where);
  return s;
}

double EpsilonSchedule::epsilon(std::int64_t episode) const {
  if (decay >= 1.0) return std::max(epsilon_min, epsilon0);
  return std::max(epsilon_min, epsilon0 * std::pow(decay, static_cast<double>(episode)));
}

void EpsilonSchedule::validate(std::string_view where) const {
  check(epsilon0 >= 0.0 && epsilon0 <= 1.0, where, "epsilon0", "must be in [0, 1]");
  check(epsilon_min >= 0.0 && epsilon_min <= epsilon0, where, "epsilon_min",
        "must be in [0, epsilon0]");
  check(decay > 0.0 && decay <= 1.0, where, "decay", "must be in (0, 1]");
}

nlohmann::json EpsilonSchedule::to_json() const {
  return {{"epsilon0", epsilon0}, {"epsilon_min", epsilon_min}, {"decay", decay}};
}

EpsilonSchedule EpsilonSchedule::from_json(const nlohmann::json& j, const std::string& where) {
  EpsilonSchedule s;
  s.epsilon0 = finite_number(member(j, where, "epsilon0"), where, "epsilon0");
  s.epsilon_min = finite_number(member(j, where, "epsilon_min"), where, "epsilon_min");
  s.decay = finite_number(member(j, where, "decay"), where, "decay");
  s.validate(where);
  return s;
}

}  // namespace cvarl::learn
