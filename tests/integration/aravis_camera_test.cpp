// The Aravis driver against the simulated GigE Vision camera on loopback: discovery, features,
// software triggers with the frames' content checked, timeouts, and a camera that vanishes.
#include <gtest/gtest.h>

#include <cstdio>
#include <thread>

#include "camera/aravis/aravis_camera.hpp"
#include "camera/sim/sim_gige_camera.hpp"

namespace phenorig::camera {
namespace {

// Each frame: every pixel of row y is (frame number * 16 + y) mod 256, so a test can tell
// frames and rows apart.
struct Pattern {
  int frames = 0;
  void operator()(const SimImage& im) {
    ++frames;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) im.data[static_cast<size_t>(y) * im.width + x] = static_cast<uint8_t>(frames * 16 + y);
  }
};

TEST(AravisCamera, SoftwareTriggeredFramesCarryTheirContent) {
  auto sim = SimGigECamera::Start("PHENOT1");
  ASSERT_TRUE(sim) << sim.error().message;
  auto pattern = std::make_shared<Pattern>();
  (*sim)->SetFill([pattern](const SimImage& im) { (*pattern)(im); });
  (*sim)->SetTriggerFrequency(200);
  auto cam = OpenAravisCamera("PHENOT1");
  ASSERT_TRUE(cam) << cam.error().message;
  EXPECT_EQ((*cam)->Info().id, "Aravis-Fake-PHENOT1");
  ASSERT_TRUE((*cam)->SetTrigger({TriggerMode::kSoftware}));
  ASSERT_TRUE((*cam)->SetExposureUs(2000));
  // 320 x 256 (80 KB) frames: full 512 x 512 frames (256 KB, more than the default 212 KB socket
  // buffer) came back incomplete now and then on a busy 2-core machine, a host tuning matter
  // (net.core.rmem_default) rather than the driver's; the smaller frames never did in 30 runs.
  ASSERT_TRUE((*cam)->SetRoi({0, 0, 320, 256}));
  ASSERT_TRUE((*cam)->Start());
  uint64_t last_id = 0;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE((*cam)->SoftwareTrigger());
    auto f = (*cam)->Grab(std::chrono::milliseconds(3000));
    ASSERT_TRUE(f) << f.error().message;
    EXPECT_EQ(f->width, 320) << "sized from the buffer, as the region of interest says";
    EXPECT_EQ(f->height, 256);
    EXPECT_EQ(f->source_format, "Mono8");
    ASSERT_EQ(f->rgb.size(), 320u * 256 * 3);
    // Row 10 of the frame that was filled: grey (R = G = B), the pattern's value.
    const uint8_t v = f->rgb[(10 * 320 + 7) * 3];
    EXPECT_EQ(f->rgb[(10 * 320 + 7) * 3 + 1], v);
    EXPECT_EQ(static_cast<uint8_t>(v - 10), static_cast<uint8_t>(f->rgb[(0 * 320 + 7) * 3])) << "rows differ by one";
    // Frame ids start near 65400 and wrap; only their order matters.
    if (k > 0) {
      EXPECT_NE(f->frame_id, last_id);
    }
    last_id = f->frame_id;
  }
  EXPECT_GE(pattern->frames, 3);
}

TEST(AravisCamera, LineTriggerThroughTheSimCameraXml) {
  // The host sets up a hardware trigger on Line0, as on the real rig; the simulated line pulses.
  auto sim = SimGigECamera::Start("PHENOT5", PHENORIG_SOURCE_DIR "/rigs/sim-camera.xml");
  ASSERT_TRUE(sim) << sim.error().message;
  (*sim)->SetTriggerFrequency(200);
  auto cam = OpenAravisCamera("PHENOT5");
  ASSERT_TRUE(cam) << cam.error().message;
  // Our XML is the one served: it has no Software trigger source, only the line.
  EXPECT_FALSE((*cam)->SetTrigger({TriggerMode::kSoftware}));
  ASSERT_TRUE((*cam)->SetTrigger({TriggerMode::kLine, "Line0", true}));
  ASSERT_TRUE((*cam)->SetExposureUs(1000));
  ASSERT_TRUE((*cam)->SetRoi({0, 0, 320, 256}));  // small frames, as above
  ASSERT_TRUE((*cam)->Start());
  for (int k = 0; k < 3; ++k) {
    (*sim)->PulseLine();
    auto f = (*cam)->Grab(std::chrono::milliseconds(3000));
    ASSERT_TRUE(f) << "pulse " << k << ": " << f.error().message;
    EXPECT_EQ(f->width, 320);
  }
}

// A serial that does not fit GigE Vision's 16-byte register is refused up front (Aravis's fake
// camera came up half-made with one and answered discovery with an all-zero address).
TEST(AravisCamera, ASimulatedCameraSerialTooLongForItsRegisterIsRefused) {
  auto sim = SimGigECamera::Start("PHENORIG-BROWSER");  // 16 characters
  ASSERT_FALSE(sim);
  EXPECT_EQ(sim.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(sim.error().message.find("must be 1 to 15 characters"), std::string::npos) << sim.error().message;
  EXPECT_TRUE(SimGigECamera::Start("PHENORIG-15CHAR")) << "15 characters fit";
}

TEST(AravisCamera, NoTriggerMeansATimeoutNotAHang) {
  auto sim = SimGigECamera::Start("PHENOT2");
  ASSERT_TRUE(sim);
  auto cam = OpenAravisCamera("PHENOT2");
  ASSERT_TRUE(cam);
  ASSERT_TRUE((*cam)->SetTrigger({TriggerMode::kSoftware}));
  ASSERT_TRUE((*cam)->Start());
  const auto t0 = std::chrono::steady_clock::now();
  auto f = (*cam)->Grab(std::chrono::milliseconds(300));
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, ErrorCode::kTimeout);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(3));
}

TEST(AravisCamera, AVanishedCameraIsNamedAsSuch) {
  auto sim = SimGigECamera::Start("PHENOT3");
  ASSERT_TRUE(sim);
  auto cam = OpenAravisCamera("PHENOT3");
  ASSERT_TRUE(cam);
  ASSERT_TRUE((*cam)->SetTrigger({TriggerMode::kSoftware}));
  ASSERT_TRUE((*cam)->Start());
  sim->reset();  // unplugged
  auto f = (*cam)->Grab(std::chrono::milliseconds(300));
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, ErrorCode::kConnection) << f.error().message;
  EXPECT_NE(f.error().message.find("unplugged"), std::string::npos) << f.error().message;
}

TEST(AravisCamera, DiscoveryFeaturesAndUnknownIds) {
  auto sim = SimGigECamera::Start("PHENOT4");
  ASSERT_TRUE(sim);
  bool listed = false;
  for (const CameraInfo& c : ListAravisCameras()) listed = listed || (c.serial == "PHENOT4" && c.address == "127.0.0.1");
  EXPECT_TRUE(listed);
  auto cam = OpenAravisCamera("PHENOT4");
  ASSERT_TRUE(cam);
  auto features = (*cam)->Features();
  ASSERT_TRUE(features);
  bool model = false;
  for (const auto& [name, value] : *features) model = model || (name == "DeviceModelName" && value == "Fake");
  EXPECT_TRUE(model);
  EXPECT_FALSE((*cam)->SetPixelFormat("NoSuchFormat"));
  auto missing = OpenAravisCamera("NOPE-404");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("camera 'NOPE-404' not found"), std::string::npos) << missing.error().message;
}

TEST(CameraCli, GrabWritesAFrameAndUnknownCamerasAreNamed) {
  const std::string out = "/tmp/phenorig-grab-" + std::to_string(getpid()) + ".ppm";
  FILE* p = popen((std::string(PHENORIG_BIN_DIR) + "/phenorig camera grab --simulate --out " + out + " 2>&1").c_str(), "r");
  char line[512] = {0};
  std::fgets(line, sizeof line, p);
  EXPECT_EQ(WEXITSTATUS(pclose(p)), 0) << line;
  FILE* f = std::fopen(out.c_str(), "rb");
  ASSERT_NE(f, nullptr) << line;
  char magic[3] = {0};
  int w = 0, h = 0;
  EXPECT_EQ(std::fscanf(f, "%2s %d %d", magic, &w, &h), 3);
  std::fclose(f);
  std::remove(out.c_str());
  EXPECT_STREQ(magic, "P6");
  EXPECT_EQ(w, 512);
  EXPECT_EQ(h, 512);
  // With the rig file, the frame is the rig's: 1280x1024 RGB8, not the camera's power-up 512x512 Mono8.
  p = popen((std::string(PHENORIG_BIN_DIR) + "/phenorig camera grab --simulate --rig " PHENORIG_SOURCE_DIR "/rigs/sim.toml --out " +
             out + " 2>&1").c_str(), "r");
  std::string said;  // an incomplete frame over loopback is re-triggered, with a line saying so first
  while (std::fgets(line, sizeof line, p) != nullptr) said += line;
  EXPECT_EQ(WEXITSTATUS(pclose(p)), 0) << said;
  EXPECT_NE(said.find(": 1280x1024 RGB8 frame"), std::string::npos) << said;
  f = std::fopen(out.c_str(), "rb");
  ASSERT_NE(f, nullptr) << said;
  EXPECT_EQ(std::fscanf(f, "%2s %d %d", magic, &w, &h), 3);
  std::fclose(f);
  std::remove(out.c_str());
  EXPECT_EQ(w, 1280);
  EXPECT_EQ(h, 1024);
  p = popen((std::string(PHENORIG_BIN_DIR) + "/phenorig camera grab --camera NOPE-1 2>&1").c_str(), "r");
  std::fgets(line, sizeof line, p);
  EXPECT_EQ(WEXITSTATUS(pclose(p)), 1);
  EXPECT_NE(std::string(line).find("camera 'NOPE-1' not found"), std::string::npos) << line;
}

}  // namespace
}  // namespace phenorig::camera
