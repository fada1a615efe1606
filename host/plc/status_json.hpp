// A controller's status as JSON, as `phenorig turntable status --json` prints it and phenorigd's
// /api/rig serves it: one shape for scripts and the dashboard.
#pragma once
#include <nlohmann/json.hpp>

#include "turntable_client.hpp"

namespace phenorig::plc {

inline nlohmann::json StatusJson(const TurntableStatus& s) {
  return {{"state", StateName(s.state)},
          {"fault", s.fault == Fault::kNone ? "" : FaultName(s.fault)},
          {"fault_code", static_cast<int>(s.fault)},
          {"fault_action", FaultAction(s.fault)},
          {"homed", s.homed()},
          {"moving", s.moving()},
          {"angle_deg", s.angle_deg},
          {"position_steps", s.position_steps},
          {"speed_rpm", s.speed_rpm},
          {"steps_per_rev", s.steps_per_rev},
          {"trigger_count", s.trigger_count},
          {"uptime_s", s.uptime_ms / 1000.0}};
}

}  // namespace phenorig::plc
