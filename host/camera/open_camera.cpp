#include "open_camera.hpp"

#include "aravis/aravis_camera.hpp"
#include "libcamera/libcamera_camera.hpp"
#include "v4l2/v4l2_camera.hpp"

namespace phenorig::camera {

std::vector<CameraInfo> ListCameras() {
  std::vector<CameraInfo> all = ListAravisCameras();
  for (auto* list : {&ListV4l2Cameras, &ListLibcameraCameras}) {
    auto more = list();
    all.insert(all.end(), more.begin(), more.end());
  }
  return all;
}

Result<std::unique_ptr<Camera>> OpenCamera(const std::string& driver, const std::string& id) {
  if (driver == "aravis" || driver == "sim") return OpenAravisCamera(id);
  if (driver == "v4l2") return OpenV4l2Camera(id);
  if (driver == "libcamera") return OpenLibcameraCamera(id);
  return Fail(ErrorCode::kInvalidArgument, "unknown camera driver '" + driver + "' (aravis, sim, v4l2 or libcamera)");
}

}  // namespace phenorig::camera
