// The simulated camera at the hardware edge: Aravis's own GigE Vision fake camera
// (ArvGvFakeCamera) served on loopback, so the host reaches it through the real Aravis driver,
// GVCP and GVSP included. What it shows comes from a fill callback (rig-sim renders the scene
// there); frames go out when triggered in software, or when TriggerSoftware is set for it.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "util/result.hpp"

typedef struct _ArvGvFakeCamera ArvGvFakeCamera;

namespace phenorig::camera {

struct SimImage {
  uint8_t* data;
  size_t size;
  int width, height;
  bool rgb;  // RGB8 when true, else Mono8
  uint32_t exposure_us;
  // The frame's stamp on the camera's clock, sent in the GVSP leader. Aravis stamps the moment
  // its stream thread makes the frame; a fill that knows when the exposure really began (on the
  // simulated world's clock) sets it.
  uint64_t timestamp_ns;
};

class SimGigECamera {
 public:
  using Fill = std::function<void(SimImage& image)>;

  // serial: the device id becomes "Aravis-Fake-<serial>". genicam_xml: empty for Aravis's own.
  static Result<std::unique_ptr<SimGigECamera>> Start(const std::string& serial, const std::string& genicam_xml = "");
  ~SimGigECamera();

  std::string device_id() const { return "Aravis-Fake-" + serial_; }
  void SetFill(Fill fill);
  // The fake camera's stream thread wakes this often (Aravis's default is 25 Hz).
  void SetTriggerFrequency(double hz);
  // The simulated hardware line: with rigs/sim-camera.xml, whose TriggerSource Line0 is the fake
  // camera's software source, this exposes one frame as a pulse on the camera's input would.
  void PulseLine();

 private:
  SimGigECamera() = default;
  static void FillThunk(void* buffer, void* self, uint32_t exposure_us, uint32_t gain, uint32_t pixel_format);

  ArvGvFakeCamera* fake_ = nullptr;
  std::string serial_;
  Fill fill_;
};

}  // namespace phenorig::camera
