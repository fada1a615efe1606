// Where the camera trigger fires during a rotation.
//
// Targets are computed on demand from the plan (no table of positions, no heap): pulse j of a
// plan with L angles per turn is at turn j / L, angle index j % L, so a 1000-turn plan costs
// the same memory as a one-turn plan. Each target is a whole microstep, the nearest to its angle.
#pragma once
#include <stdint.h>

namespace phenorig::fw {

class TriggerPlan {
 public:
  static constexpr uint16_t kMaxListAngles = 64;

  // Evenly spaced: per_turn angles, the first at offset_cdeg from the start position.
  void ArmEven(int64_t start, int8_t direction, int32_t steps_per_rev, uint16_t per_turn,
               uint16_t offset_cdeg, uint16_t turns);
  // Explicit angles (centidegrees from the start, any order; sorted here).
  void ArmList(int64_t start, int8_t direction, int32_t steps_per_rev, const uint16_t* angles_cdeg,
               uint16_t count, uint16_t turns);
  void Disarm() { planned_ = fired_ = 0; }

  bool Armed() const { return fired_ < planned_; }
  // True when position has reached or passed the next target in the direction of motion.
  bool Due(int64_t position) const;
  // The next target's position; valid while Armed().
  int64_t NextTarget() const;
  void MarkFired() { ++fired_; }

  uint32_t planned() const { return planned_; }
  uint32_t fired() const { return fired_; }

 private:
  int64_t OffsetInTurn(uint32_t index) const;

  int64_t start_ = 0;
  int8_t direction_ = 1;
  int32_t steps_per_rev_ = 1;
  uint16_t per_turn_ = 0;   // evenly spaced when > 0
  uint16_t offset_cdeg_ = 0;
  uint16_t list_[kMaxListAngles] = {};
  uint16_t list_count_ = 0;
  uint32_t planned_ = 0;
  uint32_t fired_ = 0;
};

}  // namespace phenorig::fw
