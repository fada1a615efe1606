#include "scan_writer.hpp"

#include <filesystem>

#include "frame_png.hpp"
#include "util/atomic_file.hpp"

namespace phenorig::acquire {
namespace fs = std::filesystem;

namespace {

// The frame's PNG made during the turn where there is one (see FrameCollector), else now.
Result<void> WritePng(const std::string& path, const TakenFrame& t) {
  std::vector<uint8_t> encoded;
  if (t.png.empty()) {
    auto png = EncodePng(t.frame);
    if (!png) return Fail(png.error().code, path + ": " + png.error().message);
    encoded = std::move(*png);
  }
  const std::vector<uint8_t>& png = t.png.empty() ? encoded : t.png;
  return WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace

Result<void> WriteScanFolder(const std::string& dir, const TurnResult& turn, const ScanInfo& info, const rig::RigFile& rig,
                             int images_planned) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "images", ec);
  if (ec) return Fail(ErrorCode::kIo, dir + ": cannot create the scan folder (" + ec.message() + ")");
  nlohmann::ordered_json j;
  j["format"] = "phenorig-scan/1";
  j["plant"] = info.plant_id;
  j["stage"] = info.stage;
  j["started_utc"] = info.started_utc;
  j["rig"] = {{"path", rig.path}, {"name", rig.name}, {"hash", store::FileHash(rig.path)}};
  // The reference object the frames show, so that the scan is reconstructed by its own rig's.
  j["reference"] = {{"shape", rig.reference.shape}, {"size_m", rig.reference.size_m}, {"colour_rgb", rig.reference.colour_rgb}};
  int width = rig.camera.width, height = rig.camera.height;
  if (!turn.frames.empty()) {
    width = turn.frames.front().frame.width;
    height = turn.frames.front().frame.height;
  }
  const rig::CameraRig geometry = rig::CameraRigFromFile(rig);
  const rig::Pinhole pin = geometry.intrinsics.Resized(width, height);
  j["camera"] = {{"id", info.camera.id}, {"vendor", info.camera.vendor}, {"model", info.camera.model},
                 {"serial", info.camera.serial}, {"driver", info.camera.driver},
                 {"exposure_us", rig.camera.exposure_us}, {"gain_db", rig.camera.gain_db},
                 {"pixel_format", rig.camera.pixel_format}, {"width", width}, {"height", height},
                 {"fx", pin.fx}, {"fy", pin.fy}, {"cx", pin.cx}, {"cy", pin.cy}, {"distortion", geometry.distortion},
                 {"calibration", rig.camera.calibrated ? rig.camera.calibrated->path : "none (the rig file's nominal camera)"},
                 {"calibration_hash", rig.camera.calibrated ? store::FileHash(rig.camera.calibrated->path) : ""},
                 {"calibration_rms_px", rig.camera.calibrated ? nlohmann::json(rig.camera.calibrated->rms_px) : nlohmann::json(nullptr)},
                 {"world_to_camera", store::MatrixJson(geometry.world_to_camera)},
                 {"table_rotation", "+angle about z: a table point p is at Rz(angle) p in the world"}};
  j["images_planned"] = images_planned;
  nlohmann::json frames = nlohmann::json::array();
  for (const TakenFrame& t : turn.frames) {
    const std::string file = store::FrameFileName(t.index, t.angle_deg);
    if (auto ok = WritePng((fs::path(dir) / file).string(), t); !ok) return ok;
    frames.push_back({{"file", file}, {"index", t.index}, {"angle_deg", t.angle_deg},
                      {"trigger_time_s", t.trigger_time_s}, {"position_steps", t.position_steps},
                      {"frame_id", t.frame.frame_id}, {"device_timestamp_ns", t.frame.device_timestamp_ns},
                      {"source_format", t.frame.source_format}, {"reshot", t.reshot}});
  }
  j["frames"] = frames;
  j["missing"] = turn.missing;
  nlohmann::json log = nlohmann::json::array();
  for (const auto& p : turn.log)
    log.push_back({{"index", p.index}, {"angle_deg", p.angle_deg}, {"position_steps", p.position_steps}, {"time_us", p.time_us}});
  j["trigger_log"] = log;
  j["pairing"] = {{"clock_rate", turn.clock_rate}, {"worst_residual_s", turn.worst_residual_s},
                  {"extra_frames", turn.extra_frames}, {"incomplete_frames", turn.incomplete_frames},
                  {"reshot", turn.reshot}};
  j["timings_s"] = {{"turn", turn.turn_s}, {"reshoot", turn.reshoot_s}};
  if (!turn.failure.empty()) j["failure"] = turn.failure;
  return WriteFileAtomically((fs::path(dir) / "scan.json").string(), j.dump(2) + "\n");
}

}  // namespace phenorig::acquire
