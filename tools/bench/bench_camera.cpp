// bench_camera: frames per second and MB/s the host receives from the simulated GigE camera at
// 1280x1024 RGB8 over loopback, through phenorig's Aravis driver (software trigger, wait for
// the frame, convert to RGB) and through bare Aravis doing the same loop with no conversion (the
// peer, same run, same camera); then the renderer's time per frame for a soybean scene.
#include <arv.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "camera/aravis/aravis_camera.hpp"
#include "camera/sim/sim_gige_camera.hpp"
#include "plant-synth/plant.hpp"
#include "rig-sim/render/scene_renderer.hpp"
#include "rig/camera_geometry.hpp"

using namespace phenorig;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kWidth = 1280, kHeight = 1024, kFrames = 60;

double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// phenorig's driver: trigger, grab (timeout 2 s), convert; incomplete frames are counted.
void RunDriver(const std::string& id, double& fps, int& lost) {
  auto cam = camera::OpenAravisCamera(id);
  if (!cam) {
    std::fprintf(stderr, "%s\n", cam.error().message.c_str());
    return;
  }
  (*cam)->SetPixelFormat("RGB8");
  (*cam)->SetRoi({0, 0, kWidth, kHeight});
  (*cam)->SetTrigger({camera::TriggerMode::kSoftware});
  (*cam)->Start();
  lost = 0;
  const auto t0 = Clock::now();
  for (int i = 0; i < kFrames; ++i) {
    (*cam)->SoftwareTrigger();
    if (!(*cam)->Grab(std::chrono::milliseconds(2000))) ++lost;
  }
  fps = kFrames / Since(t0);
  (*cam)->Stop();
}

// Bare Aravis: the same loop with the library's own calls and no conversion.
void RunBare(const std::string& id, double& fps, int& lost) {
  GError* e = nullptr;
  ArvCamera* cam = arv_camera_new(id.c_str(), &e);
  if (cam == nullptr) return;
  if (ARV_IS_GV_DEVICE(arv_camera_get_device(cam)))
    arv_gv_device_set_stream_options(ARV_GV_DEVICE(arv_camera_get_device(cam)), ARV_GV_STREAM_OPTION_PACKET_SOCKET_DISABLED);
  arv_camera_set_pixel_format_from_string(cam, "RGB8", nullptr);
  arv_camera_set_region(cam, 0, 0, kWidth, kHeight, nullptr);
  arv_camera_set_string(cam, "TriggerMode", "On", nullptr);
  arv_camera_set_string(cam, "TriggerSource", "Software", nullptr);
  ArvStream* stream = arv_camera_create_stream(cam, nullptr, nullptr, nullptr);
  const guint payload = arv_camera_get_payload(cam, nullptr);
  for (int i = 0; i < 8; ++i) arv_stream_push_buffer(stream, arv_buffer_new(payload, nullptr));
  arv_camera_start_acquisition(cam, nullptr);
  lost = 0;
  const auto t0 = Clock::now();
  for (int i = 0; i < kFrames; ++i) {
    arv_camera_software_trigger(cam, nullptr);
    ArvBuffer* b = arv_stream_timeout_pop_buffer(stream, 2000000);
    if (b == nullptr || arv_buffer_get_status(b) != ARV_BUFFER_STATUS_SUCCESS) ++lost;
    if (b != nullptr) arv_stream_push_buffer(stream, b);
  }
  fps = kFrames / Since(t0);
  arv_camera_stop_acquisition(cam, nullptr);
  g_object_unref(stream);
  g_object_unref(cam);
}

}  // namespace

int main() {
  const unsigned cores = std::thread::hardware_concurrency();
  auto sim = camera::SimGigECamera::Start("PHENORIG-BENCH");  // Aravis's own XML: software trigger
  if (!sim) {
    std::fprintf(stderr, "bench_camera: %s\n", sim.error().message.c_str());
    return 1;
  }
  (*sim)->SetTriggerFrequency(1000);
  (*sim)->SetFill([](const camera::SimImage& im) {
    for (size_t i = 0; i < im.size; ++i) im.data[i] = static_cast<uint8_t>(i * 7);
  });
  const double mb = kWidth * kHeight * 3 / 1e6;
  double driver_fps = 0, bare_fps = 0;
  int driver_lost = 0, bare_lost = 0;
  RunBare((*sim)->device_id(), bare_fps, bare_lost);
  RunDriver((*sim)->device_id(), driver_fps, driver_lost);
  std::printf("machine: %u cores\n", cores);
  std::printf("%-44s %8s %9s %6s\n", "1280x1024 RGB8 over loopback, trigger+grab", "fps", "MB/s", "lost");
  std::printf("%-44s %8.1f %9.1f %6d\n", "phenorig Aravis driver (with RGB conversion)", driver_fps, driver_fps * mb, driver_lost);
  std::printf("%-44s %8.1f %9.1f %6d\n", "bare Aravis (peer, no conversion)", bare_fps, bare_fps * mb, bare_lost);
  std::printf("ratio phenorig / bare Aravis: %.2f\n", bare_fps > 0 ? driver_fps / bare_fps : 0.0);

  synth::PlantSpec spec;
  spec.stage = "V5";
  auto plant = synth::GeneratePlant(spec);
  const rigsim::SceneRenderer renderer(*plant);
  rig::CameraRig rig;
  rig.intrinsics = {kWidth, kHeight, 1500, 1500, (kWidth - 1) / 2.0, (kHeight - 1) / 2.0};
  rig.world_to_camera = rig::LookAtAxis(1.4, 30, 0.12);
  const auto t0 = Clock::now();
  const int renders = 10;
  for (int i = 0; i < renders; ++i) renderer.Render(rig, i * 36.0, i);
  std::printf("render, soybean V5 at 1280x1024 with 2x2 supersampling: %.3f s per frame on %u cores\n", Since(t0) / renders,
              cores);
  return 0;
}
