// The rig file's devices, opened and set up as [turntable] and [camera] say.
#pragma once
#include <memory>
#include <string>

#include "camera/camera.hpp"
#include "plc/turntable_client.hpp"
#include "rig/rig_file.hpp"
#include "turn_acquisition.hpp"

namespace phenorig::acquire {

// Connects, checks the controller's identity (unless the profile says not to) and sets its
// watchdog, so the table stops by itself if this host goes away mid-turn.
Result<std::unique_ptr<plc::TurntableClient>> ConnectTurntable(const rig::RigFile& rig);

// Sets what [camera] says of the image: pixel format, size, exposure and gain. Every command
// that opens the rig's camera (a scan, a grab, calibration) goes through here, so a frame looks
// the same whichever took it.
Result<void> ApplyRigCameraSettings(camera::Camera& camera, const rig::CameraOptions& options);

// Opens the camera (id_override, else [camera] id, else the first found), applies the rig's
// settings, then the trigger (the hardware line for rotation scans).
Result<std::unique_ptr<camera::Camera>> OpenRigCamera(const rig::RigFile& rig, const std::string& id_override,
                                                     const camera::TriggerSettings& trigger);

// What [acquisition] trigger and the camera's driver imply: the camera's trigger settings and how
// stop-and-shoot frames are taken. Cameras on Aravis are wired to the controller's trigger line;
// V4L2 and libcamera ones free-run (and then only stop-and-shoot scans them).
camera::TriggerSettings CameraTriggerFor(const rig::RigFile& rig);
Shot ShotFor(const rig::RigFile& rig);
bool StopAndShoot(const rig::RigFile& rig);

}  // namespace phenorig::acquire
