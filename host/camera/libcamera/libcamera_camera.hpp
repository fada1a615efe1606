// Raspberry Pi class cameras (CSI sensors) through libcamera: RGB888 frames from a viewfinder
// stream, exposure and analogue gain as controls. These sensors have no trigger input here, so
// only free run is offered (stop-and-shoot takes the next frame after the table settles).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "camera/camera.hpp"

namespace phenorig::camera {

std::vector<CameraInfo> ListLibcameraCameras();

// id: libcamera's camera id as listed; empty takes the first.
Result<std::unique_ptr<Camera>> OpenLibcameraCamera(const std::string& id);

}  // namespace phenorig::camera
