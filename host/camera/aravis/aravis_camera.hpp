// GigE Vision and USB3 Vision cameras through Aravis 0.8 and the GenICam standard feature names
// (TriggerMode, TriggerSource, TriggerActivation, TriggerSoftware, ExposureTime or
// ExposureTimeAbs, Gain or GainRaw, PixelFormat).
#pragma once
#include "camera/camera.hpp"

namespace phenorig::camera {

// Every Aravis camera on the network and the USB bus, after a fresh discovery.
std::vector<CameraInfo> ListAravisCameras();
// id: an Aravis device id ("Vendor-Serial"), a serial number or an IP address; empty for the
// first camera found.
Result<std::unique_ptr<Camera>> OpenAravisCamera(const std::string& id);

}  // namespace phenorig::camera
