#include "v4l2_camera.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace phenorig::camera {
namespace {

int Ioctl(int fd, unsigned long request, void* arg) {
  int rc;
  do rc = ioctl(fd, request, arg);
  while (rc == -1 && errno == EINTR);
  return rc;
}

std::string Errno() { return std::strerror(errno); }

bool QueryCapture(int fd, v4l2_capability& cap) {
  std::memset(&cap, 0, sizeof cap);
  if (Ioctl(fd, VIDIOC_QUERYCAP, &cap) != 0) return false;
  const uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  return (caps & V4L2_CAP_VIDEO_CAPTURE) && (caps & V4L2_CAP_STREAMING);
}

std::vector<std::string> VideoNodes() {
  std::vector<std::string> nodes;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev", ec))
    if (e.path().filename().string().rfind("video", 0) == 0) nodes.push_back(e.path().string());
  std::sort(nodes.begin(), nodes.end());
  return nodes;
}

CameraInfo Describe(const std::string& node, const v4l2_capability& cap) {
  CameraInfo info;
  info.id = node;
  info.vendor = reinterpret_cast<const char*>(cap.driver);
  info.model = reinterpret_cast<const char*>(cap.card);
  info.address = reinterpret_cast<const char*>(cap.bus_info);
  info.driver = "v4l2";
  return info;
}

class V4l2Camera : public Camera {
 public:
  V4l2Camera(int fd, CameraInfo info) : fd_(fd), info_(std::move(info)) {}
  ~V4l2Camera() override {
    (void)Stop();
    close(fd_);
  }

  CameraInfo Info() const override { return info_; }

  Result<void> SetPixelFormat(const std::string& format) override {
    if (format == "YUYV" || format == "RGB8" || format == "Mono8") fourcc_ = V4L2_PIX_FMT_YUYV;
    else if (format == "MJPEG") fourcc_ = V4L2_PIX_FMT_MJPEG;
    else
      return Fail(ErrorCode::kInvalidArgument, info_.id + ": pixel format " + format + ": V4L2 cameras here take YUYV or MJPEG");
    return ApplyFormat();
  }
  Result<void> SetRoi(const Roi& roi) override {
    if (roi.x != 0 || roi.y != 0)
      return Fail(ErrorCode::kInvalidArgument, info_.id + ": V4L2 capture has no region offset; give a size only");
    width_ = roi.width;
    height_ = roi.height;
    return ApplyFormat();
  }
  Result<void> SetExposureUs(double us) override {
    // V4L2's absolute exposure is in units of 100 us; auto exposure must be off first.
    if (auto ok = SetControl(V4L2_CID_EXPOSURE_AUTO, V4L2_EXPOSURE_MANUAL, "exposure mode"); !ok) return ok;
    return SetControl(V4L2_CID_EXPOSURE_ABSOLUTE, static_cast<int>(us / 100 + 0.5), "exposure");
  }
  Result<void> SetGainDb(double db) override {
    return Fail(ErrorCode::kInvalidArgument, info_.id + ": V4L2 gain is in device units, not dB (asked for " +
                                                 std::to_string(db) + " dB); leave gain_db at 0");
  }
  Result<void> SetTrigger(const TriggerSettings& trigger) override {
    if (trigger.mode != TriggerMode::kFreeRun)
      return Fail(ErrorCode::kInvalidArgument,
                  info_.id + ": V4L2 cameras free-run only (no trigger input): use stop-and-shoot in the rig file");
    return {};
  }
  Result<void> Start() override {
    if (streaming_) return {};
    if (auto ok = ApplyFormat(); !ok) return ok;
    v4l2_requestbuffers req{};
    req.count = 4;
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    if (Ioctl(fd_, VIDIOC_REQBUFS, &req) != 0 || req.count < 2)
      return Fail(ErrorCode::kConnection, info_.id + ": cannot allocate capture buffers (" + Errno() + ")");
    for (uint32_t i = 0; i < req.count; ++i) {
      v4l2_buffer b{};
      b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      b.memory = V4L2_MEMORY_MMAP;
      b.index = i;
      if (Ioctl(fd_, VIDIOC_QUERYBUF, &b) != 0) return Fail(ErrorCode::kConnection, info_.id + ": QUERYBUF: " + Errno());
      void* p = mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, b.m.offset);
      if (p == MAP_FAILED) return Fail(ErrorCode::kConnection, info_.id + ": mmap: " + Errno());
      buffers_.push_back({p, b.length});
      if (Ioctl(fd_, VIDIOC_QBUF, &b) != 0) return Fail(ErrorCode::kConnection, info_.id + ": QBUF: " + Errno());
    }
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (Ioctl(fd_, VIDIOC_STREAMON, &type) != 0) return Fail(ErrorCode::kConnection, info_.id + ": STREAMON: " + Errno());
    streaming_ = true;
    return {};
  }
  Result<void> Stop() override {
    if (streaming_) {
      v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      Ioctl(fd_, VIDIOC_STREAMOFF, &type);
      streaming_ = false;
    }
    for (const auto& b : buffers_) munmap(b.first, b.second);
    buffers_.clear();
    return {};
  }
  Result<void> SoftwareTrigger() override {
    return Fail(ErrorCode::kInvalidArgument, info_.id + ": V4L2 cameras free-run: take the next frame instead");
  }
  Result<Frame> Grab(std::chrono::milliseconds timeout) override {
    if (!streaming_) return Fail(ErrorCode::kInvalidArgument, info_.id + ": Grab() before Start()");
    pollfd p{fd_, POLLIN, 0};
    const int rc = poll(&p, 1, static_cast<int>(timeout.count()));
    if (rc == 0) return Fail(ErrorCode::kTimeout, info_.id + ": no frame within " + std::to_string(timeout.count()) + " ms");
    if (rc < 0 || (p.revents & (POLLERR | POLLHUP)))
      return Fail(ErrorCode::kConnection, info_.id + ": the camera stopped answering: unplugged?");
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    if (Ioctl(fd_, VIDIOC_DQBUF, &b) != 0)
      return Fail(ErrorCode::kConnection, info_.id + ": the camera stopped answering (" + Errno() + "): unplugged?");
    Frame f;
    f.width = width_;
    f.height = height_;
    f.frame_id = b.sequence;
    f.device_timestamp_ns = static_cast<uint64_t>(b.timestamp.tv_sec) * 1000000000ull + b.timestamp.tv_usec * 1000ull;
    f.host_time = std::chrono::system_clock::now();
    const auto* data = static_cast<const uint8_t*>(buffers_[b.index].first);
    Result<void> converted;
    if (fourcc_ == V4L2_PIX_FMT_MJPEG) {
      f.source_format = "MJPEG";
      converted = MjpegToRgb(data, b.bytesused, width_, height_, f.rgb);
    } else {
      f.source_format = "YUYV";
      YuyvToRgb(data, width_, height_, f.rgb);
    }
    Ioctl(fd_, VIDIOC_QBUF, &b);
    if (!converted) return Fail(ErrorCode::kProtocol, info_.id + ": " + converted.error().message);
    return f;
  }
  Result<std::vector<std::pair<std::string, std::string>>> Features() override {
    std::vector<std::pair<std::string, std::string>> out = {{"Driver", info_.vendor}, {"Card", info_.model},
                                                            {"Bus", info_.address}};
    v4l2_queryctrl q{};
    q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
    while (Ioctl(fd_, VIDIOC_QUERYCTRL, &q) == 0) {
      if (!(q.flags & V4L2_CTRL_FLAG_DISABLED) && q.type != V4L2_CTRL_TYPE_CTRL_CLASS) {
        v4l2_control c{q.id, 0};
        if (Ioctl(fd_, VIDIOC_G_CTRL, &c) == 0) out.emplace_back(reinterpret_cast<const char*>(q.name), std::to_string(c.value));
      }
      q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
    }
    return out;
  }

 private:
  Result<void> ApplyFormat() {
    if (streaming_) return Fail(ErrorCode::kInvalidArgument, info_.id + ": stop acquisition before changing the format");
    v4l2_format fmt{};
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (Ioctl(fd_, VIDIOC_G_FMT, &fmt) != 0) return Fail(ErrorCode::kConnection, info_.id + ": G_FMT: " + Errno());
    if (width_ > 0) fmt.fmt.pix.width = width_;
    if (height_ > 0) fmt.fmt.pix.height = height_;
    fmt.fmt.pix.pixelformat = fourcc_;
    fmt.fmt.pix.field = V4L2_FIELD_NONE;
    if (Ioctl(fd_, VIDIOC_S_FMT, &fmt) != 0) return Fail(ErrorCode::kInvalidArgument, info_.id + ": S_FMT: " + Errno());
    if (fmt.fmt.pix.pixelformat != fourcc_)
      return Fail(ErrorCode::kInvalidArgument, info_.id + ": the camera does not offer " +
                                                   std::string(fourcc_ == V4L2_PIX_FMT_MJPEG ? "MJPEG" : "YUYV"));
    width_ = static_cast<int>(fmt.fmt.pix.width);  // the driver picks the nearest size it has
    height_ = static_cast<int>(fmt.fmt.pix.height);
    return {};
  }
  Result<void> SetControl(uint32_t id, int value, const char* what) {
    v4l2_control c{id, value};
    if (Ioctl(fd_, VIDIOC_S_CTRL, &c) != 0)
      return Fail(ErrorCode::kInvalidArgument, info_.id + ": " + what + " " + std::to_string(value) + ": " + Errno());
    return {};
  }

  int fd_;
  CameraInfo info_;
  uint32_t fourcc_ = V4L2_PIX_FMT_YUYV;
  int width_ = 0, height_ = 0;
  bool streaming_ = false;
  std::vector<std::pair<void*, size_t>> buffers_;
};

}  // namespace

std::vector<CameraInfo> ListV4l2Cameras() {
  std::vector<CameraInfo> out;
  for (const std::string& node : VideoNodes()) {
    const int fd = open(node.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) continue;
    v4l2_capability cap;
    if (QueryCapture(fd, cap)) out.push_back(Describe(node, cap));
    close(fd);
  }
  return out;
}

Result<std::unique_ptr<Camera>> OpenV4l2Camera(const std::string& id) {
  std::string node = id;
  if (id.empty() || id.rfind("/dev/", 0) != 0) {
    const auto cams = ListV4l2Cameras();
    auto it = std::find_if(cams.begin(), cams.end(),
                           [&](const CameraInfo& c) { return id.empty() || c.model == id || c.address == id; });
    if (it == cams.end())
      return Fail(ErrorCode::kConnection, id.empty() ? "no V4L2 capture device found (/dev/video*)"
                                                     : "no V4L2 capture device '" + id + "' (" + std::to_string(cams.size()) + " found)");
    node = it->id;
  }
  const int fd = open(node.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return Fail(ErrorCode::kConnection, "cannot open " + node + ": " + Errno());
  v4l2_capability cap;
  if (!QueryCapture(fd, cap)) {
    close(fd);
    return Fail(ErrorCode::kConnection, node + " is not a V4L2 video capture device with streaming I/O");
  }
  return std::unique_ptr<Camera>(new V4l2Camera(fd, Describe(node, cap)));
}

void YuyvToRgb(const uint8_t* yuyv, int width, int height, std::vector<uint8_t>& rgb) {
  rgb.resize(static_cast<size_t>(width) * height * 3);
  const cv::Mat src(height, width, CV_8UC2, const_cast<uint8_t*>(yuyv));
  cv::Mat dst(height, width, CV_8UC3, rgb.data());
  cv::cvtColor(src, dst, cv::COLOR_YUV2RGB_YUYV);
}

Result<void> MjpegToRgb(const uint8_t* data, size_t size, int width, int height, std::vector<uint8_t>& rgb) {
  const cv::Mat encoded(1, static_cast<int>(size), CV_8UC1, const_cast<uint8_t*>(data));
  cv::Mat bgr = cv::imdecode(encoded, cv::IMREAD_COLOR);
  if (bgr.empty()) return Fail(ErrorCode::kProtocol, "MJPEG frame of " + std::to_string(size) + " bytes does not decode");
  if (bgr.cols != width || bgr.rows != height)
    return Fail(ErrorCode::kProtocol, "MJPEG frame is " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                                          ", expected " + std::to_string(width) + "x" + std::to_string(height));
  rgb.resize(static_cast<size_t>(width) * height * 3);
  cv::Mat dst(height, width, CV_8UC3, rgb.data());
  cv::cvtColor(bgr, dst, cv::COLOR_BGR2RGB);
  return {};
}

}  // namespace phenorig::camera
