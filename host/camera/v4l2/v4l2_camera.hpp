// UVC and other V4L2 capture devices (webcams, USB microscopes): mmap streaming, YUYV and MJPEG
// converted to 8-bit RGB. UVC has no trigger input, so only free run is offered; a rig that
// needs angles from such a camera uses stop-and-shoot and takes the next frame after settling.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "camera/camera.hpp"

namespace phenorig::camera {

// Every /dev/video* that can capture video, with its card name and bus.
std::vector<CameraInfo> ListV4l2Cameras();

// id: a device path (/dev/video0), or a card name or bus info as ListV4l2Cameras() reports;
// empty takes the first.
Result<std::unique_ptr<Camera>> OpenV4l2Camera(const std::string& id);

// The conversions, on their own for tests. YUYV: 4:2:2, Y0 U Y1 V per two pixels (BT.601).
void YuyvToRgb(const uint8_t* yuyv, int width, int height, std::vector<uint8_t>& rgb);
Result<void> MjpegToRgb(const uint8_t* data, size_t size, int width, int height, std::vector<uint8_t>& rgb);

}  // namespace phenorig::camera
