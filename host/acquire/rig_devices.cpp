#include "rig_devices.hpp"

#include "camera/open_camera.hpp"

namespace phenorig::acquire {

Result<std::unique_ptr<plc::TurntableClient>> ConnectTurntable(const rig::RigFile& rig) {
  auto opts = rig::TurntableClientOptions(rig);
  if (!opts) return tl::unexpected(opts.error());
  auto client = plc::TurntableClient::Connect(*opts);
  if (!client) return client;
  if (opts->profile.identify)
    if (auto ok = (*client)->SetWatchdog(static_cast<uint16_t>(rig.turntable.watchdog_ms)); !ok) return tl::unexpected(ok.error());
  return client;
}

Result<void> ApplyRigCameraSettings(camera::Camera& c, const rig::CameraOptions& o) {
  if (auto ok = c.SetPixelFormat(o.pixel_format); !ok) return ok;
  if (auto ok = c.SetRoi({0, 0, o.width, o.height}); !ok) return ok;
  if (auto ok = c.SetExposureUs(o.exposure_us); !ok) return ok;
  if (o.gain_db != 0)
    if (auto ok = c.SetGainDb(o.gain_db); !ok) return ok;
  return {};
}

Result<std::unique_ptr<camera::Camera>> OpenRigCamera(const rig::RigFile& rig, const std::string& id_override,
                                                     const camera::TriggerSettings& trigger) {
  const std::string id = id_override.empty() ? rig.camera.id : id_override;
  auto cam = camera::OpenCamera(rig.camera.driver_name(), id);
  if (!cam) return cam;
  if (auto ok = ApplyRigCameraSettings(**cam, rig.camera); !ok) return tl::unexpected(ok.error());
  if (auto ok = (*cam)->SetTrigger(trigger); !ok) return tl::unexpected(ok.error());
  return cam;
}

namespace {
bool OnTriggerLine(const rig::RigFile& rig) { using Driver = rig::CameraOptions::Driver;
  return rig.camera.driver == Driver::kAravis || rig.camera.driver == Driver::kSim; }
}  // namespace

camera::TriggerSettings CameraTriggerFor(const rig::RigFile& rig) {
  if (OnTriggerLine(rig)) return {camera::TriggerMode::kLine, "Line0", true};
  return {camera::TriggerMode::kFreeRun};
}

Shot ShotFor(const rig::RigFile& rig) { return OnTriggerLine(rig) ? Shot::kLinePulse : Shot::kNextFrame; }

bool StopAndShoot(const rig::RigFile& rig) { return rig.acquisition.trigger == rig::AcquisitionOptions::Trigger::kStopAndShoot || !OnTriggerLine(rig); }

}  // namespace phenorig::acquire
