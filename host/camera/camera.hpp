// One interface for every camera the rig can use (GigE Vision and USB3 Vision through Aravis,
// V4L2, libcamera, and the simulated GigE camera), so a rig file's `driver` key swaps them and
// nothing else changes.
#pragma once
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "util/result.hpp"

namespace phenorig::camera {

struct CameraInfo {
  std::string id;        // what Open() takes
  std::string vendor, model, serial;
  std::string address;   // IP address, USB path or device node
  std::string driver;    // aravis | v4l2 | libcamera
};

enum class TriggerMode { kFreeRun, kSoftware, kLine };

struct TriggerSettings {
  TriggerMode mode = TriggerMode::kFreeRun;
  std::string line = "Line0";   // hardware input, with kLine
  bool rising_edge = true;
};

struct Roi {
  int x = 0, y = 0, width = 0, height = 0;  // width 0: the whole sensor
};

// A received image, converted to 8-bit RGB (rows top first, 3 bytes a pixel).
struct Frame {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
  std::string source_format;        // the camera's pixel format, e.g. Mono8, BayerRG8, RGB8
  uint64_t frame_id = 0;            // the camera's counter: may start anywhere and wrap
  uint64_t device_timestamp_ns = 0;
  std::chrono::system_clock::time_point host_time;
  double exposure_us = 0;
};

class Camera {
 public:
  virtual ~Camera() = default;
  virtual CameraInfo Info() const = 0;
  virtual Result<void> SetPixelFormat(const std::string& format) = 0;
  virtual Result<void> SetRoi(const Roi& roi) = 0;
  virtual Result<void> SetExposureUs(double exposure_us) = 0;
  virtual Result<void> SetGainDb(double gain_db) = 0;
  virtual Result<void> SetTrigger(const TriggerSettings& trigger) = 0;
  virtual Result<void> Start() = 0;
  virtual Result<void> Stop() = 0;
  virtual Result<void> SoftwareTrigger() = 0;
  // The next frame, or an error after the timeout (a missing trigger, an unplugged camera).
  virtual Result<Frame> Grab(std::chrono::milliseconds timeout) = 0;
  // Name -> value of the GenICam features the camera reports (for `phenorig camera features`).
  virtual Result<std::vector<std::pair<std::string, std::string>>> Features() = 0;
};

}  // namespace phenorig::camera
