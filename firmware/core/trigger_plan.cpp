#include "trigger_plan.hpp"

namespace phenorig::fw {

namespace {
constexpr int64_t kCentidegreesPerTurn = 36000;
// Nearest integer of num / den for non-negative num and positive den.
int64_t RoundDiv(int64_t num, int64_t den) { return (num + den / 2) / den; }
}  // namespace

void TriggerPlan::ArmEven(int64_t start, int8_t direction, int32_t steps_per_rev, uint16_t per_turn,
                          uint16_t offset_cdeg, uint16_t turns) {
  start_ = start;
  direction_ = direction < 0 ? -1 : 1;
  steps_per_rev_ = steps_per_rev;
  per_turn_ = per_turn;
  offset_cdeg_ = static_cast<uint16_t>(offset_cdeg % kCentidegreesPerTurn);
  list_count_ = 0;
  planned_ = static_cast<uint32_t>(per_turn) * turns;
  fired_ = 0;
}

void TriggerPlan::ArmList(int64_t start, int8_t direction, int32_t steps_per_rev, const uint16_t* angles_cdeg,
                          uint16_t count, uint16_t turns) {
  start_ = start;
  direction_ = direction < 0 ? -1 : 1;
  steps_per_rev_ = steps_per_rev;
  per_turn_ = 0;
  list_count_ = count > kMaxListAngles ? kMaxListAngles : count;
  // Insertion sort: at most 64 entries, done once per rotation.
  for (uint16_t i = 0; i < list_count_; ++i) {
    const uint16_t v = static_cast<uint16_t>(angles_cdeg[i] % kCentidegreesPerTurn);
    uint16_t j = i;
    for (; j > 0 && list_[j - 1] > v; --j) list_[j] = list_[j - 1];
    list_[j] = v;
  }
  planned_ = static_cast<uint32_t>(list_count_) * turns;
  fired_ = 0;
}

int64_t TriggerPlan::OffsetInTurn(uint32_t index) const {
  if (per_turn_ > 0) {
    // (offset + index * 360 / N) degrees, in microsteps, rounded once from exact integers.
    const int64_t num = (static_cast<int64_t>(offset_cdeg_) * per_turn_ + index * kCentidegreesPerTurn) *
                        steps_per_rev_;
    return RoundDiv(num, kCentidegreesPerTurn * per_turn_);
  }
  return RoundDiv(static_cast<int64_t>(list_[index]) * steps_per_rev_, kCentidegreesPerTurn);
}

int64_t TriggerPlan::NextTarget() const {
  const uint32_t per_turn = per_turn_ > 0 ? per_turn_ : list_count_;
  const uint32_t turn = fired_ / per_turn;
  const uint32_t index = fired_ % per_turn;
  const int64_t distance = static_cast<int64_t>(turn) * steps_per_rev_ + OffsetInTurn(index);
  return start_ + direction_ * distance;
}

bool TriggerPlan::Due(int64_t position) const {
  if (!Armed()) return false;
  return (position - NextTarget()) * direction_ >= 0;
}

}  // namespace phenorig::fw
