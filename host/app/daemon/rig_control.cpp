#include "rig_control.hpp"

#include <chrono>

#include "camera/open_camera.hpp"
#include "plc/status_json.hpp"
#include "plc/turntable_client.hpp"

namespace phenorig::daemon {

namespace {

// A connection as the rig file names it; one that moves the table arms the watchdog first (so a
// table homing for us stops by itself if phenorigd dies), one that only reads writes nothing.
Result<std::unique_ptr<plc::TurntableClient>> Connect(const rig::RigFile& rig, bool moves) {
  auto options = rig::TurntableClientOptions(rig);
  if (!options) return tl::unexpected(options.error());
  auto client = plc::TurntableClient::Connect(*options);
  if (!client) return client;
  if (moves && options->profile.identify)
    if (auto ok = (*client)->SetWatchdog(static_cast<uint16_t>(rig.turntable.watchdog_ms)); !ok)
      return tl::unexpected(ok.error());
  return client;
}

Result<nlohmann::json> StatusNow(plc::TurntableClient& client) {
  auto status = client.ReadStatus();
  if (!status) return tl::unexpected(status.error());
  nlohmann::json j = plc::StatusJson(*status);
  j["reachable"] = true;
  j["url"] = client.url();
  const auto& id = client.identity();
  j["firmware"] = std::to_string(id.firmware_major) + "." + std::to_string(id.firmware_minor);
  return j;
}

}  // namespace

nlohmann::json ControllerState(const rig::RigFile& rig) {
  auto client = Connect(rig, false);
  if (!client) return {{"reachable", false}, {"error", client.error().message}};
  auto status = StatusNow(**client);
  if (!status) return {{"reachable", false}, {"error", status.error().message}};
  return *status;
}

nlohmann::json CameraState(const rig::RigFile& rig, const std::string& camera_id) {
  const std::string id = camera_id.empty() ? rig.camera.id : camera_id;
  nlohmann::json j = {{"driver", rig.camera.driver_name()}, {"id", id}};
  auto camera = camera::OpenCamera(rig.camera.driver_name(), id);
  j["present"] = camera.has_value();
  if (!camera) {
    j["error"] = camera.error().message;
    return j;
  }
  const camera::CameraInfo info = (*camera)->Info();
  j["vendor"] = info.vendor;
  j["model"] = info.model;
  j["serial"] = info.serial;
  j["address"] = info.address;
  return j;
}

Result<nlohmann::json> HomeTable(const rig::RigFile& rig) {
  auto client = Connect(rig, true);
  if (!client) return tl::unexpected(client.error());
  if (auto ok = (*client)->Home(); !ok) return tl::unexpected(ok.error());
  // The controller gives up on its own after HR HOMING_TIMEOUT_S (120 s by default, 600 at most)
  // and latches a fault, which WaitUntilIdle reports.
  auto done = (*client)->WaitUntilIdle(std::chrono::seconds(610), {});
  if (!done) return tl::unexpected(done.error());
  return StatusNow(**client);
}

Result<nlohmann::json> ClearTableFaults(const rig::RigFile& rig) {
  auto client = Connect(rig, false);
  if (!client) return tl::unexpected(client.error());
  if (auto ok = (*client)->ClearFaults(); !ok) return tl::unexpected(ok.error());
  return StatusNow(**client);
}

}  // namespace phenorig::daemon
