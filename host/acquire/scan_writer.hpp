// Writes a turn's frames and its record as a scan folder (format: host/store/scan_folder.hpp).
#pragma once
#include <string>

#include "camera/camera.hpp"
#include "rig/rig_file.hpp"
#include "store/scan_folder.hpp"
#include "turn_acquisition.hpp"

namespace phenorig::acquire {

struct ScanInfo {
  std::string plant_id, stage;
  std::string started_utc;  // ISO 8601
  camera::CameraInfo camera;
};

// Writes the frames and scan.json under dir (created). Frames already written stay if a later
// one fails (a full disk, say): the error names the file, and scan.json is not written.
Result<void> WriteScanFolder(const std::string& dir, const TurnResult& turn, const ScanInfo& info, const rig::RigFile& rig,
                             int images_planned);

}  // namespace phenorig::acquire
