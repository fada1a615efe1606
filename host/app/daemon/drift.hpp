// The rig's own figures scan by scan, from each stored scan's recon.json: the reference object's
// disagreement with the calibration's scale (|scale - 1|) and COLMAP's reprojection error, with a
// warning when the latest scans drift beyond the rig file's [quality] bounds (a reference that
// reads 3 % off, a camera knocked out of calibration).
#pragma once
#include <nlohmann/json.hpp>

#include "rig_service.hpp"

namespace phenorig::daemon {

// The last `last_n` stored scans (all when 0). Keys: scans [{scan, plant, created_utc,
// reference_disagreement, reprojection_error_px}], warnings [text].
nlohmann::json DriftReport(RigService& service, size_t last_n);

}  // namespace phenorig::daemon
