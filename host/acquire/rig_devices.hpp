// The rig file's devices, opened and set up as [turntable] and [camera] say.
#pragma once
#include <memory>
#include <string>

#include "camera/camera.hpp"
#include "plc/turntable_client.hpp"
#include "rig/rig_file.hpp"

namespace phenorig::acquire {

// Connects, checks the controller's identity (unless the profile says not to) and sets its
// watchdog, so the table stops by itself if this host goes away mid-turn.
Result<std::unique_ptr<plc::TurntableClient>> ConnectTurntable(const rig::RigFile& rig);

// Opens the camera (id_override, else [camera] id, else the first found), then sets pixel format,
// size, exposure, gain and the trigger (the hardware line for rotation scans).
Result<std::unique_ptr<camera::Camera>> OpenRigCamera(const rig::RigFile& rig, const std::string& id_override,
                                                     const camera::TriggerSettings& trigger);

}  // namespace phenorig::acquire
