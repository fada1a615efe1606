// A camera by driver name, as a rig file's [camera] driver gives it: aravis (and sim, the
// simulated GigE camera, reached through Aravis), v4l2 or libcamera.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "camera.hpp"

namespace phenorig::camera {

// Every camera every driver finds.
std::vector<CameraInfo> ListCameras();

Result<std::unique_ptr<Camera>> OpenCamera(const std::string& driver, const std::string& id);

}  // namespace phenorig::camera
