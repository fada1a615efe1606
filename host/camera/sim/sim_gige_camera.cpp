#include "sim_gige_camera.hpp"

#include <arv.h>

namespace phenorig::camera {

Result<std::unique_ptr<SimGigECamera>> SimGigECamera::Start(const std::string& serial, const std::string& genicam_xml) {
  // The GigE Vision bootstrap register holds 16 bytes with its terminating zero; Aravis's fake
  // camera would otherwise come up half-made, answering discovery with garbage.
  constexpr size_t kMaxSerialChars = 15;
  if (serial.empty() || serial.size() > kMaxSerialChars)
    return Fail(ErrorCode::kInvalidArgument, "camera serial '" + serial + "' must be 1 to " + std::to_string(kMaxSerialChars) +
                                                 " characters (GigE Vision's serial number register)");
  std::unique_ptr<SimGigECamera> s(new SimGigECamera());
  s->serial_ = serial;
  s->fake_ = genicam_xml.empty() ? arv_gv_fake_camera_new("lo", serial.c_str())
                                 : arv_gv_fake_camera_new_full("lo", serial.c_str(), genicam_xml.c_str());
  if (s->fake_ == nullptr || !arv_gv_fake_camera_is_running(s->fake_))
    return Fail(ErrorCode::kConnection, "cannot start the simulated GigE camera on the loopback interface" +
                                            (genicam_xml.empty() ? std::string() : " with " + genicam_xml));
  return s;
}

SimGigECamera::~SimGigECamera() {
  if (fake_ != nullptr) g_object_unref(fake_);
}

void SimGigECamera::FillThunk(void* buffer, void* self, uint32_t exposure_us, uint32_t, uint32_t pixel_format) {
  auto* me = static_cast<SimGigECamera*>(self);
  auto* b = static_cast<ArvBuffer*>(buffer);
  size_t size = 0;
  auto* data = const_cast<uint8_t*>(static_cast<const uint8_t*>(arv_buffer_get_data(b, &size)));
  SimImage image{data, size, arv_buffer_get_image_width(b), arv_buffer_get_image_height(b),
                 pixel_format == ARV_PIXEL_FORMAT_RGB_8_PACKED, exposure_us, arv_buffer_get_timestamp(b)};
  if (!me->fill_) return;
  me->fill_(image);
  arv_buffer_set_timestamp(b, image.timestamp_ns);
}

void SimGigECamera::SetFill(Fill fill) {
  fill_ = std::move(fill);
  arv_fake_camera_set_fill_pattern(arv_gv_fake_camera_get_fake_camera(fake_),
                                   reinterpret_cast<ArvFakeCameraFillPattern>(&SimGigECamera::FillThunk), this);
}

void SimGigECamera::PulseLine() {
  arv_fake_camera_write_register(arv_gv_fake_camera_get_fake_camera(fake_), ARV_FAKE_CAMERA_REGISTER_TRIGGER_SOFTWARE, 1);
}

void SimGigECamera::SetTriggerFrequency(double hz) {
  arv_fake_camera_set_trigger_frequency(arv_gv_fake_camera_get_fake_camera(fake_), hz);
}

}  // namespace phenorig::camera
