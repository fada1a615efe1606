#include "frame_png.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace phenorig::acquire {

Result<std::vector<uint8_t>> EncodePng(const camera::Frame& f) {
  if (f.width <= 0 || f.height <= 0 || f.rgb.size() != static_cast<size_t>(f.width) * f.height * 3)
    return Fail(ErrorCode::kInvalidArgument, "the frame is empty or not RGB8");
  cv::Mat rgb(f.height, f.width, CV_8UC3, const_cast<uint8_t*>(f.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);  // OpenCV writes BGR
  std::vector<uint8_t> png;
  try {
    if (cv::imencode(".png", bgr, png, {cv::IMWRITE_PNG_COMPRESSION, 1})) return png;
  } catch (const cv::Exception& e) {
    return Fail(ErrorCode::kIo, std::string("cannot encode the frame as PNG: ") + e.what());
  }
  return Fail(ErrorCode::kIo, "cannot encode the frame as PNG");
}

}  // namespace phenorig::acquire
