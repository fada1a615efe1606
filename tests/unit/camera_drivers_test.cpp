// The V4L2 and libcamera drivers up to the device boundary: their conversions, and their
// answers when there is no device. Streaming from a real device runs only where one exists.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "camera/libcamera/libcamera_camera.hpp"
#include "camera/open_camera.hpp"
#include "camera/v4l2/v4l2_camera.hpp"

namespace phenorig::camera {
namespace {

TEST(V4l2Conversion, YuyvGreyAndPrimariesFollowBt601) {
  // Two pixels per 4 bytes: Y0 U Y1 V. Grey: U = V = 128, so R = G = B = 1.164 (Y - 16).
  std::vector<uint8_t> yuyv = {16, 128, 235, 128,    // black, white
                               81, 90, 81, 240};     // BT.601 red: Y 81, Cb 90, Cr 240
  std::vector<uint8_t> rgb;
  YuyvToRgb(yuyv.data(), 4, 1, rgb);
  ASSERT_EQ(rgb.size(), 12u);
  EXPECT_LE(rgb[0], 2);    // black
  EXPECT_GE(rgb[3], 253);  // white
  // Red within the 8-bit rounding of the BT.601 matrix (a few levels).
  EXPECT_GE(rgb[6], 245);
  EXPECT_LE(rgb[7], 8);
  EXPECT_LE(rgb[8], 8);
}

TEST(V4l2Conversion, MjpegDecodesAndChecksItsSize) {
  cv::Mat bgr(16, 24, CV_8UC3, cv::Scalar(30, 200, 60));  // B G R
  std::vector<uint8_t> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, 100}));
  std::vector<uint8_t> rgb;
  ASSERT_TRUE(MjpegToRgb(jpeg.data(), jpeg.size(), 24, 16, rgb));
  EXPECT_NEAR(rgb[0], 60, 3);   // R: JPEG at quality 100 keeps a flat colour within a few levels
  EXPECT_NEAR(rgb[1], 200, 3);
  EXPECT_NEAR(rgb[2], 30, 3);
  auto wrong = MjpegToRgb(jpeg.data(), jpeg.size(), 640, 480, rgb);
  ASSERT_FALSE(wrong);
  EXPECT_NE(wrong.error().message.find("24x16, expected 640x480"), std::string::npos) << wrong.error().message;
  const uint8_t junk[] = {0xff, 0xd8, 0x00, 0x11};
  EXPECT_FALSE(MjpegToRgb(junk, sizeof junk, 24, 16, rgb));
}

TEST(V4l2Camera, MissingAndWrongDevicesGetOneClearMessage) {
  auto missing = OpenV4l2Camera("/dev/video-phenorig-none");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().message, "cannot open /dev/video-phenorig-none: No such file or directory");
  auto not_video = OpenV4l2Camera("/dev/null");
  ASSERT_FALSE(not_video);
  EXPECT_EQ(not_video.error().message, "/dev/null is not a V4L2 video capture device with streaming I/O");
  auto by_name = OpenV4l2Camera("No Such Webcam");
  ASSERT_FALSE(by_name);
  EXPECT_NE(by_name.error().message.find("no V4L2 capture device 'No Such Webcam'"), std::string::npos);
}

TEST(V4l2Camera, StreamsAFrameFromARealDevice) {
  const auto cams = ListV4l2Cameras();
  if (cams.empty()) GTEST_SKIP() << "no V4L2 capture device on this machine (/dev/video*)";
  auto cam = OpenV4l2Camera(cams.front().id);
  ASSERT_TRUE(cam) << cam.error().message;
  ASSERT_TRUE((*cam)->SetTrigger({TriggerMode::kFreeRun}));
  EXPECT_FALSE((*cam)->SetTrigger({TriggerMode::kLine})) << "UVC has no trigger input";
  ASSERT_TRUE((*cam)->Start());
  auto f = (*cam)->Grab(std::chrono::milliseconds(5000));
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(f->rgb.size(), static_cast<size_t>(f->width) * f->height * 3);
}

TEST(LibcameraCamera, AnUnknownCameraIsNamed) {
  auto cam = OpenLibcameraCamera("imx477-phenorig-none");
  ASSERT_FALSE(cam);
  EXPECT_NE(cam.error().message.find("no libcamera camera 'imx477-phenorig-none'"), std::string::npos)
      << cam.error().message;
}

TEST(LibcameraCamera, StreamsAFrameFromARealCamera) {
  const auto cams = ListLibcameraCameras();
  if (cams.empty()) GTEST_SKIP() << "no libcamera camera on this machine";
  auto cam = OpenLibcameraCamera(cams.front().id);
  ASSERT_TRUE(cam) << cam.error().message;
  ASSERT_TRUE((*cam)->Start());
  auto f = (*cam)->Grab(std::chrono::milliseconds(5000));
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(f->rgb.size(), static_cast<size_t>(f->width) * f->height * 3);
}

TEST(OpenCamera, AnUnknownDriverIsNamed) {
  auto cam = OpenCamera("firewire", "x");
  ASSERT_FALSE(cam);
  EXPECT_EQ(cam.error().message, "unknown camera driver 'firewire' (aravis, sim, v4l2 or libcamera)");
}

}  // namespace
}  // namespace phenorig::camera
