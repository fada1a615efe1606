#include "libcamera_camera.hpp"

#include <sys/mman.h>

#include <libcamera/libcamera.h>

#include <cmath>
#include <cstdlib>
#include <condition_variable>
#include <deque>
#include <mutex>

namespace phenorig::camera {
namespace {

namespace lc = libcamera;

// libcamera allows one camera manager per process: started on first use, kept for the process.
lc::CameraManager& Manager() {
  static std::unique_ptr<lc::CameraManager> manager = [] {
    // libcamera logs at INFO to stderr by default; keep its errors, unless the user asks for more.
    setenv("LIBCAMERA_LOG_LEVELS", "*:ERROR", /*overwrite=*/0);
    auto m = std::make_unique<lc::CameraManager>();
    m->start();
    return m;
  }();
  return *manager;
}

CameraInfo Describe(const std::shared_ptr<lc::Camera>& cam) {
  CameraInfo info;
  info.id = cam->id();
  info.model = cam->id();
  info.driver = "libcamera";
  return info;
}

class LibcameraCamera : public Camera {
 public:
  explicit LibcameraCamera(std::shared_ptr<lc::Camera> cam) : cam_(std::move(cam)), info_(Describe(cam_)) {}
  ~LibcameraCamera() override {
    (void)Stop();
    cam_->release();
  }

  CameraInfo Info() const override { return info_; }
  Result<void> SetPixelFormat(const std::string& format) override {
    if (format != "RGB8")
      return Fail(ErrorCode::kInvalidArgument, info_.id + ": pixel format " + format + ": libcamera frames come as RGB8 here");
    return {};
  }
  Result<void> SetRoi(const Roi& roi) override {
    if (roi.x != 0 || roi.y != 0)
      return Fail(ErrorCode::kInvalidArgument, info_.id + ": libcamera streams have no region offset; give a size only");
    width_ = roi.width;
    height_ = roi.height;
    return {};
  }
  Result<void> SetExposureUs(double us) override {
    controls_.set(lc::controls::ExposureTime, static_cast<int32_t>(us));
    return {};
  }
  Result<void> SetGainDb(double db) override {
    controls_.set(lc::controls::AnalogueGain, static_cast<float>(std::pow(10.0, db / 20.0)));
    return {};
  }
  Result<void> SetTrigger(const TriggerSettings& trigger) override {
    if (trigger.mode != TriggerMode::kFreeRun)
      return Fail(ErrorCode::kInvalidArgument, info_.id + ": libcamera cameras free-run only here: use stop-and-shoot");
    return {};
  }
  Result<void> Start() override {
    if (running_) return {};
    config_ = cam_->generateConfiguration({lc::StreamRole::Viewfinder});
    if (!config_) return Fail(ErrorCode::kConnection, info_.id + ": no viewfinder configuration");
    lc::StreamConfiguration& sc = config_->at(0);
    sc.pixelFormat = lc::formats::RGB888;
    if (width_ > 0) sc.size = lc::Size(width_, height_);
    if (config_->validate() == lc::CameraConfiguration::Invalid || cam_->configure(config_.get()) != 0)
      return Fail(ErrorCode::kInvalidArgument, info_.id + ": the camera refuses RGB888 at the asked size");
    if (sc.pixelFormat != lc::formats::RGB888)
      return Fail(ErrorCode::kInvalidArgument, info_.id + ": the camera offers " + sc.pixelFormat.toString() + ", not RGB888");
    width_ = static_cast<int>(sc.size.width);
    height_ = static_cast<int>(sc.size.height);
    stride_ = sc.stride;
    allocator_ = std::make_unique<lc::FrameBufferAllocator>(cam_);
    if (allocator_->allocate(sc.stream()) < 0) return Fail(ErrorCode::kConnection, info_.id + ": cannot allocate buffers");
    for (const auto& buffer : allocator_->buffers(sc.stream())) {
      std::unique_ptr<lc::Request> r = cam_->createRequest();
      if (!r || r->addBuffer(sc.stream(), buffer.get()) != 0)
        return Fail(ErrorCode::kConnection, info_.id + ": cannot set up a capture request");
      requests_.push_back(std::move(r));
    }
    cam_->requestCompleted.connect(this, &LibcameraCamera::OnCompleted);
    if (cam_->start(&controls_) != 0) return Fail(ErrorCode::kConnection, info_.id + ": cannot start the camera");
    running_ = true;
    for (auto& r : requests_) cam_->queueRequest(r.get());
    return {};
  }
  Result<void> Stop() override {
    if (!running_) return {};
    cam_->stop();
    cam_->requestCompleted.disconnect(this);
    requests_.clear();
    allocator_.reset();
    running_ = false;
    return {};
  }
  Result<void> SoftwareTrigger() override {
    return Fail(ErrorCode::kInvalidArgument, info_.id + ": libcamera cameras free-run: take the next frame instead");
  }
  Result<Frame> Grab(std::chrono::milliseconds timeout) override {
    if (!running_) return Fail(ErrorCode::kInvalidArgument, info_.id + ": Grab() before Start()");
    std::unique_lock<std::mutex> lock(mutex_);
    if (!ready_.wait_for(lock, timeout, [&] { return !frames_.empty() || failed_; }))
      return Fail(ErrorCode::kTimeout, info_.id + ": no frame within " + std::to_string(timeout.count()) + " ms");
    if (failed_) return Fail(ErrorCode::kConnection, info_.id + ": the camera stopped delivering frames: unplugged?");
    Frame f = std::move(frames_.front());
    frames_.pop_front();
    return f;
  }
  Result<std::vector<std::pair<std::string, std::string>>> Features() override {
    std::vector<std::pair<std::string, std::string>> out = {{"Id", info_.id}};
    for (const auto& [id, info] : cam_->controls()) out.emplace_back(id->name(), info.toString());
    return out;
  }

 private:
  // libcamera's thread: copy the frame out, hand the request back.
  void OnCompleted(lc::Request* request) {
    if (request->status() == lc::Request::RequestCancelled) return;
    const auto& [stream, buffer] = *request->buffers().begin();
    (void)stream;
    Frame f;
    f.width = width_;
    f.height = height_;
    f.source_format = "RGB888";
    f.frame_id = buffer->metadata().sequence;
    f.device_timestamp_ns = buffer->metadata().timestamp;
    f.host_time = std::chrono::system_clock::now();
    const lc::FrameBuffer::Plane& plane = buffer->planes()[0];
    void* map = mmap(nullptr, plane.length + plane.offset, PROT_READ, MAP_SHARED, plane.fd.get(), 0);
    if (map == MAP_FAILED) {
      std::lock_guard<std::mutex> lock(mutex_);
      failed_ = true;
      ready_.notify_all();
      return;
    }
    const auto* src = static_cast<const uint8_t*>(map) + plane.offset;
    f.rgb.resize(static_cast<size_t>(width_) * height_ * 3);
    // libcamera's RGB888 is B, G, R in memory (DRM fourcc order): swap to R, G, B.
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x)
        for (int c = 0; c < 3; ++c) f.rgb[(static_cast<size_t>(y) * width_ + x) * 3 + c] = src[y * stride_ + x * 3 + (2 - c)];
    munmap(map, plane.length + plane.offset);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (frames_.size() >= 4) frames_.pop_front();  // a slow reader gets the newest frames
      frames_.push_back(std::move(f));
    }
    ready_.notify_one();
    request->reuse(lc::Request::ReuseBuffers);
    cam_->queueRequest(request);
  }

  std::shared_ptr<lc::Camera> cam_;
  CameraInfo info_;
  lc::ControlList controls_;
  std::unique_ptr<lc::CameraConfiguration> config_;
  std::unique_ptr<lc::FrameBufferAllocator> allocator_;
  std::vector<std::unique_ptr<lc::Request>> requests_;
  int width_ = 0, height_ = 0;
  unsigned stride_ = 0;
  bool running_ = false;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Frame> frames_;
  bool failed_ = false;
};

}  // namespace

std::vector<CameraInfo> ListLibcameraCameras() {
  std::vector<CameraInfo> out;
  for (const auto& cam : Manager().cameras()) out.push_back(Describe(cam));
  return out;
}

Result<std::unique_ptr<Camera>> OpenLibcameraCamera(const std::string& id) {
  const auto cams = Manager().cameras();
  std::shared_ptr<lc::Camera> cam;
  if (id.empty() && !cams.empty()) cam = cams.front();
  if (!id.empty()) cam = Manager().get(id);
  if (!cam)
    return Fail(ErrorCode::kConnection, id.empty() ? "no libcamera camera found"
                                                   : "no libcamera camera '" + id + "' (" + std::to_string(cams.size()) + " found)");
  if (cam->acquire() != 0) return Fail(ErrorCode::kConnection, "libcamera camera " + id + " is in use by another program");
  return std::unique_ptr<Camera>(new LibcameraCamera(cam));
}

}  // namespace phenorig::camera
