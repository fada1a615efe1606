// The rig's hardware between scans, for the operator: the controller's state (with the action
// a latched fault asks for), the camera's presence, homing and clearing faults. Each call opens
// its own Modbus connection; phenorigd runs them only while no scan holds the rig.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "util/result.hpp"
#include "rig/rig_file.hpp"

namespace phenorig::daemon {

// The controller's status as plc::StatusJson gives it, with "reachable" true and its firmware;
// or {"reachable": false, "error": why} when it does not answer.
nlohmann::json ControllerState(const rig::RigFile& rig);
// Whether the rig's camera answers discovery: {"present", "id", "driver", "vendor", "model"}.
nlohmann::json CameraState(const rig::RigFile& rig, const std::string& camera_id);
// Seeks the home sensor and waits until the table rests there; the final status.
Result<nlohmann::json> HomeTable(const rig::RigFile& rig);
// Clears the latched faults (refused by the controller while the e-stop is pressed); the status after.
Result<nlohmann::json> ClearTableFaults(const rig::RigFile& rig);

}  // namespace phenorig::daemon
