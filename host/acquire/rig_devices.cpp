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

Result<std::unique_ptr<camera::Camera>> OpenRigCamera(const rig::RigFile& rig, const std::string& id_override,
                                                     const camera::TriggerSettings& trigger) {
  const rig::CameraOptions& o = rig.camera;
  const std::string id = id_override.empty() ? o.id : id_override;
  auto cam = camera::OpenCamera(o.driver, id);
  if (!cam) return cam;
  camera::Camera& c = **cam;
  if (auto ok = c.SetPixelFormat(o.pixel_format); !ok) return tl::unexpected(ok.error());
  if (auto ok = c.SetRoi({0, 0, o.width, o.height}); !ok) return tl::unexpected(ok.error());
  if (auto ok = c.SetExposureUs(o.exposure_us); !ok) return tl::unexpected(ok.error());
  if (o.gain_db != 0)
    if (auto ok = c.SetGainDb(o.gain_db); !ok) return tl::unexpected(ok.error());
  if (auto ok = c.SetTrigger(trigger); !ok) return tl::unexpected(ok.error());
  return cam;
}

namespace {
bool OnTriggerLine(const rig::RigFile& rig) { return rig.camera.driver == "aravis" || rig.camera.driver == "sim"; }
}  // namespace

camera::TriggerSettings CameraTriggerFor(const rig::RigFile& rig) {
  if (OnTriggerLine(rig)) return {camera::TriggerMode::kLine, "Line0", true};
  return {camera::TriggerMode::kFreeRun};
}

Shot ShotFor(const rig::RigFile& rig) { return OnTriggerLine(rig) ? Shot::kLinePulse : Shot::kNextFrame; }

bool StopAndShoot(const rig::RigFile& rig) { return rig.acquisition.trigger == "stop-and-shoot" || !OnTriggerLine(rig); }

}  // namespace phenorig::acquire
