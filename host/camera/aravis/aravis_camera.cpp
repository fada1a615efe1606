#include "aravis_camera.hpp"

#include <arv.h>

#include <cstring>
#include <thread>

#include "pixel_convert.hpp"

namespace phenorig::camera {

namespace {

// Takes a GError, returns its message and frees it.
std::string Take(GError*& e) {
  std::string m = e != nullptr ? e->message : "unknown error";
  g_clear_error(&e);
  return m;
}

class AravisCamera : public Camera {
 public:
  AravisCamera(ArvCamera* camera, CameraInfo info) : camera_(camera), info_(std::move(info)) {}
  ~AravisCamera() override {
    if (stream_ != nullptr) {
      arv_camera_stop_acquisition(camera_, nullptr);
      g_object_unref(stream_);
    }
    g_object_unref(camera_);
  }

  CameraInfo Info() const override { return info_; }

  Result<void> SetPixelFormat(const std::string& format) override {
    GError* e = nullptr;
    arv_camera_set_pixel_format_from_string(camera_, format.c_str(), &e);
    if (e) return Fail(ErrorCode::kInvalidArgument, info_.id + ": pixel format " + format + ": " + Take(e));
    return {};
  }

  Result<void> SetRoi(const Roi& roi) override {
    GError* e = nullptr;
    int w = roi.width, h = roi.height;
    if (w == 0 || h == 0) {
      gint min, max;
      arv_camera_get_width_bounds(camera_, &min, &max, nullptr);
      w = max;
      arv_camera_get_height_bounds(camera_, &min, &max, nullptr);
      h = max;
    }
    arv_camera_set_region(camera_, roi.x, roi.y, w, h, &e);
    if (e) return Fail(ErrorCode::kInvalidArgument, info_.id + ": region of interest: " + Take(e));
    return {};
  }

  Result<void> SetExposureUs(double us) override {
    GError* e = nullptr;
    arv_camera_set_exposure_time(camera_, us, &e);  // ExposureTime or ExposureTimeAbs, whichever exists
    if (e) return Fail(ErrorCode::kInvalidArgument, info_.id + ": exposure " + std::to_string(us) + " us: " + Take(e));
    return {};
  }

  Result<void> SetGainDb(double db) override {
    GError* e = nullptr;
    arv_camera_set_gain(camera_, db, &e);
    if (e) return Fail(ErrorCode::kInvalidArgument, info_.id + ": gain " + std::to_string(db) + " dB: " + Take(e));
    return {};
  }

  Result<void> SetTrigger(const TriggerSettings& t) override {
    GError* e = nullptr;
    if (t.mode == TriggerMode::kFreeRun) {
      arv_camera_clear_triggers(camera_, &e);
    } else {
      // FrameStart is the standard trigger selector for one exposure per trigger.
      if (arv_camera_is_feature_available(camera_, "TriggerSelector", nullptr))
        arv_camera_set_string(camera_, "TriggerSelector", "FrameStart", &e);
      if (!e) arv_camera_set_string(camera_, "TriggerMode", "On", &e);
      if (!e) arv_camera_set_string(camera_, "TriggerSource", t.mode == TriggerMode::kSoftware ? "Software" : t.line.c_str(), &e);
      if (!e && t.mode == TriggerMode::kLine && arv_camera_is_feature_available(camera_, "TriggerActivation", nullptr))
        arv_camera_set_string(camera_, "TriggerActivation", t.rising_edge ? "RisingEdge" : "FallingEdge", &e);
    }
    if (e) return Fail(ErrorCode::kInvalidArgument, info_.id + ": trigger: " + Take(e));
    trigger_ = t;
    return {};
  }

  Result<void> Start() override {
    GError* e = nullptr;
    if (stream_ == nullptr) {
      ArvDevice* device = arv_camera_get_device(camera_);
      // The packet socket needs privileges and does not see loopback streams between processes:
      // plain UDP sockets work everywhere, at a small cost in CPU.
      if (ARV_IS_GV_DEVICE(device))
        arv_gv_device_set_stream_options(ARV_GV_DEVICE(device), ARV_GV_STREAM_OPTION_PACKET_SOCKET_DISABLED);
      stream_ = arv_camera_create_stream(camera_, nullptr, nullptr, &e);
      if (stream_ == nullptr) return Fail(ErrorCode::kConnection, info_.id + ": cannot open the stream: " + Take(e));
      if (ARV_IS_GV_STREAM(stream_))
        g_object_set(stream_, "packet-resend", ARV_GV_STREAM_PACKET_RESEND_ALWAYS, "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_AUTO,
                     "frame-retention", 1000000, nullptr);
    }
    const guint payload = arv_camera_get_payload(camera_, &e);
    if (e) return Fail(ErrorCode::kConnection, info_.id + ": payload size: " + Take(e));
    for (int i = 0; i < 8; ++i) {
      ArvBuffer* buffer = arv_buffer_new(payload, nullptr);
      // Touch every page now: first-touch page faults while a frame streams in slow the receive
      // thread enough, on a busy 2-core host, for the socket to drop packets (an incomplete
      // first frame, measured in tools/bench/bench_turn.sh).
      size_t size = 0;
      if (void* data = const_cast<void*>(arv_buffer_get_data(buffer, &size))) std::memset(data, 0, size);
      arv_stream_push_buffer(stream_, buffer);
    }
    arv_camera_start_acquisition(camera_, &e);
    if (e) return Fail(ErrorCode::kConnection, info_.id + ": cannot start acquisition: " + Take(e));
    // Aravis gives no signal that its stream thread is reading yet: a frame triggered at once
    // can arrive before it does and come back incomplete. A short settle avoids that; a turn
    // starts long after anyway.
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    return {};
  }

  Result<void> Stop() override {
    GError* e = nullptr;
    arv_camera_stop_acquisition(camera_, &e);
    if (e) return Fail(ErrorCode::kConnection, info_.id + ": cannot stop acquisition: " + Take(e));
    return {};
  }

  Result<void> SoftwareTrigger() override {
    GError* e = nullptr;
    arv_camera_software_trigger(camera_, &e);
    if (e) return Fail(ErrorCode::kConnection, info_.id + ": software trigger: " + Take(e));
    return {};
  }

  Result<Frame> Grab(std::chrono::milliseconds timeout) override {
    if (stream_ == nullptr) return Fail(ErrorCode::kInvalidArgument, info_.id + ": Grab() before Start()");
    ArvBuffer* b = arv_stream_timeout_pop_buffer(stream_, static_cast<guint64>(timeout.count()) * 1000);
    if (b == nullptr) {
      // Tell a silent camera from a vanished one: a register read fails when it is gone.
      GError* e = nullptr;
      arv_camera_get_integer(camera_, "Width", &e);
      if (e) return Fail(ErrorCode::kConnection, info_.id + ": the camera stopped answering (" + Take(e) + "): unplugged?");
      return Fail(ErrorCode::kTimeout, info_.id + ": no frame within " + std::to_string(timeout.count()) + " ms");
    }
    Result<Frame> out = Fail(ErrorCode::kProtocol, "");
    if (arv_buffer_get_status(b) != ARV_BUFFER_STATUS_SUCCESS) {
      out = Fail(ErrorCode::kProtocol, info_.id + ": incomplete frame (buffer status " +
                                            std::to_string(static_cast<int>(arv_buffer_get_status(b))) + ")");
    } else {
      Frame f;
      // Size from the buffer, not the camera: the ROI may change between frames.
      f.width = arv_buffer_get_image_width(b);
      f.height = arv_buffer_get_image_height(b);
      f.frame_id = arv_buffer_get_frame_id(b);
      f.device_timestamp_ns = arv_buffer_get_timestamp(b);
      f.host_time = std::chrono::system_clock::now();
      size_t size = 0;
      const auto* data = static_cast<const uint8_t*>(arv_buffer_get_image_data(b, &size));
      const ArvPixelFormat format = arv_buffer_get_image_pixel_format(b);
      auto rgb = ToRgb8(format, data, size, f.width, f.height);
      if (rgb) {
        f.rgb = std::move(*rgb);
        f.source_format = PixelFormatName(format);
        out = std::move(f);
      } else {
        out = Fail(ErrorCode::kProtocol, info_.id + ": " + rgb.error().message);
      }
    }
    arv_stream_push_buffer(stream_, b);
    return out;
  }

  Result<std::vector<std::pair<std::string, std::string>>> Features() override {
    std::vector<std::pair<std::string, std::string>> out;
    ArvDevice* device = arv_camera_get_device(camera_);
    for (const char* name : {"DeviceVendorName", "DeviceModelName", "DeviceSerialNumber", "DeviceVersion", "Width",
                             "Height", "OffsetX", "OffsetY", "PixelFormat", "ExposureTime", "ExposureTimeAbs", "Gain",
                             "GainRaw", "TriggerMode", "TriggerSource", "TriggerActivation", "AcquisitionMode",
                             "GevSCPSPacketSize"}) {
      ArvGcNode* node = arv_device_get_feature(device, name);
      if (node == nullptr || !ARV_IS_GC_FEATURE_NODE(node)) continue;
      GError* e = nullptr;
      const char* v = arv_gc_feature_node_get_value_as_string(ARV_GC_FEATURE_NODE(node), &e);
      out.emplace_back(name, e ? "(" + Take(e) + ")" : (v ? v : ""));
    }
    return out;
  }

 private:
  ArvCamera* camera_;
  CameraInfo info_;
  ArvStream* stream_ = nullptr;
  TriggerSettings trigger_;
};

}  // namespace

std::vector<CameraInfo> ListAravisCameras() {
  arv_update_device_list();
  std::vector<CameraInfo> out;
  for (unsigned i = 0; i < arv_get_n_devices(); ++i) {
    auto s = [](const char* v) { return std::string(v ? v : ""); };
    out.push_back({s(arv_get_device_id(i)), s(arv_get_device_vendor(i)), s(arv_get_device_model(i)),
                   s(arv_get_device_serial_nbr(i)), s(arv_get_device_address(i)), "aravis"});
  }
  return out;
}

Result<std::unique_ptr<Camera>> OpenAravisCamera(const std::string& id) {
  std::string device_id;
  CameraInfo info;
  std::vector<CameraInfo> cameras;
  // Discovery is a UDP broadcast with a short wait: a busy camera (or host) can miss it, so look
  // three times before calling a camera absent.
  for (int attempt = 0; attempt < 3 && device_id.empty(); ++attempt) {
    cameras = ListAravisCameras();
    for (const CameraInfo& c : cameras)
      if (id.empty() || c.id == id || c.serial == id || c.address == id) {
        device_id = c.id;
        info = c;
        break;
      }
  }
  if (device_id.empty()) {
    std::string seen;
    for (const CameraInfo& c : cameras) seen += (seen.empty() ? "" : ", ") + c.id + " (" + c.address + ")";
    return Fail(ErrorCode::kConnection, id.empty() ? "no GigE Vision or USB3 Vision camera found"
                                                   : "camera '" + id + "' not found" +
                                                         (seen.empty() ? " (no cameras at all)" : "; found " + seen));
  }
  GError* e = nullptr;
  ArvCamera* camera = arv_camera_new(device_id.c_str(), &e);
  if (camera == nullptr) return Fail(ErrorCode::kConnection, "cannot open camera " + device_id + ": " + Take(e));
  return std::unique_ptr<Camera>(new AravisCamera(camera, info));
}

}  // namespace phenorig::camera
