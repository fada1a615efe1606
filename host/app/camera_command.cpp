#include "camera_command.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "imaging_commands.hpp"
#include "acquire/frame_png.hpp"
#include "acquire/rig_devices.hpp"
#include "camera/open_camera.hpp"
#include "camera/sim/sim_gige_camera.hpp"
#include "rig/rig_file.hpp"
#include "util/atomic_file.hpp"

namespace phenorig::app {

namespace {

struct CameraArgs {
  std::string camera, rig, out = "frame.png", driver = "aravis";
  double exposure_us = 0;
  int timeout_ms = 3000;
  bool simulate = false;
};

// Exit status 2 for what the user gave wrong (a rig file, an option), 1 for the rest.
int Report(const Error& error) {
  std::cerr << "phenorig camera: " << error.message << "\n";
  return error.code == ErrorCode::kInvalidArgument ? 2 : 1;
}
int Report(const std::string& message) { return Report(Error{ErrorCode::kIo, message}); }

// PNG (or binary PPM when the name ends in .ppm).
bool WriteImage(const std::string& path, const camera::Frame& f) {
  if (path.size() >= 4 && path.compare(path.size() - 4, 4, ".ppm") == 0) {
    std::ofstream out(path, std::ios::binary);
    out << "P6\n" << f.width << " " << f.height << "\n255\n";
    out.write(reinterpret_cast<const char*>(f.rgb.data()), static_cast<std::streamsize>(f.rgb.size()));
    return static_cast<bool>(out);
  }
  auto png = acquire::EncodePng(f);
  return png && WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(png->data()), png->size()));
}

// Resolves --camera / --rig into an id to open; --simulate starts the simulated camera first.
// With --rig the camera is set up as the rig file says (format, size, exposure, gain), exactly
// as a scan sets it.
Result<std::unique_ptr<camera::Camera>> Open(const CameraArgs& a, std::unique_ptr<camera::SimGigECamera>& sim) {
  std::string id = a.camera, driver = a.driver;
  std::optional<rig::RigFile> rig;
  if (!a.rig.empty()) {
    auto loaded = rig::ReadRigFile(a.rig);
    if (!loaded) return tl::unexpected(loaded.error());
    rig = std::move(*loaded);
    driver = rig->camera.driver_name();
    if (id.empty()) id = rig->camera.id;
  }
  if (a.simulate) {
    auto s = camera::SimGigECamera::Start("PHENORIG-SIM");
    if (!s) return tl::unexpected(s.error());
    sim = std::move(*s);
    if (id.empty()) id = sim->device_id();
  }
  auto cam = camera::OpenCamera(driver, id);
  if (cam && rig)
    if (auto ok = acquire::ApplyRigCameraSettings(**cam, rig->camera); !ok) return tl::unexpected(ok.error());
  return cam;
}

int RunList() {
  const auto cameras = camera::ListCameras();
  if (cameras.empty()) {
    std::printf("no cameras found (GigE Vision on every interface, USB3 Vision on every bus, /dev/video*, libcamera)\n");
    return 0;
  }
  std::printf("%-10s %-32s %-16s %-20s %-16s %s\n", "driver", "id", "vendor", "model", "serial", "address");
  for (const auto& c : cameras)
    std::printf("%-10s %-32s %-16s %-20s %-16s %s\n", c.driver.c_str(), c.id.c_str(), c.vendor.c_str(), c.model.c_str(),
                c.serial.c_str(), c.address.c_str());
  return 0;
}

int RunGrab(const CameraArgs& a) {
  std::unique_ptr<camera::SimGigECamera> sim;
  auto cam = Open(a, sim);
  if (!cam) return Report(cam.error());
  if (a.exposure_us > 0)
    if (auto ok = (*cam)->SetExposureUs(a.exposure_us); !ok) return Report(ok.error().message);
  // Software trigger where the camera has one; free-running cameras (V4L2, libcamera) give the
  // next frame.
  bool software = true;
  if (auto ok = (*cam)->SetTrigger({camera::TriggerMode::kSoftware}); !ok) {
    software = false;
    if (auto free = (*cam)->SetTrigger({camera::TriggerMode::kFreeRun}); !free) return Report(free.error().message);
  }
  if (auto ok = (*cam)->Start(); !ok) return Report(ok.error().message);
  // An incomplete frame (packets lost on a busy link) is shot again, up to three times.
  Result<camera::Frame> frame = Fail(ErrorCode::kProtocol, "no frame");
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (software)
      if (auto ok = (*cam)->SoftwareTrigger(); !ok) return Report(ok.error().message);
    frame = (*cam)->Grab(std::chrono::milliseconds(a.timeout_ms));
    if (frame || frame.error().code != ErrorCode::kProtocol) break;
    std::fprintf(stderr, "phenorig camera: %s; triggering again\n", frame.error().message.c_str());
  }
  if (!frame) return Report(frame.error().message);
  if (!WriteImage(a.out, *frame)) return Report("cannot write " + a.out);
  std::printf("%s: %dx%d %s frame %llu -> %s\n", (*cam)->Info().id.c_str(), frame->width, frame->height,
              frame->source_format.c_str(), static_cast<unsigned long long>(frame->frame_id), a.out.c_str());
  return 0;
}

int RunFeatures(const CameraArgs& a) {
  std::unique_ptr<camera::SimGigECamera> sim;
  auto cam = Open(a, sim);
  if (!cam) return Report(cam.error());
  auto features = (*cam)->Features();
  if (!features) return Report(features.error().message);
  for (const auto& [name, value] : *features) std::printf("%-24s %s\n", name.c_str(), value.c_str());
  return 0;
}

}  // namespace

void AddCameraCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<CameraArgs>();
  CLI::App* cam = app.add_subcommand("camera", std::string(ImagingCommandDescription("camera")));
  cam->require_subcommand(1);
  CLI::App* list = cam->add_subcommand("list", "Discover the cameras on every interface");
  CLI::App* grab = cam->add_subcommand("grab", "Take one frame (software-triggered where the camera can) and write it");
  CLI::App* features = cam->add_subcommand("features", "Print the camera's main GenICam features");
  for (CLI::App* c : {grab, features}) {
    c->add_option("--camera", a->camera, "Device id, serial or IP address (default: the rig's, else the first found)");
    c->add_option("--rig", a->rig, "Rig file: its [camera] section (driver and id)");
    c->add_option("--driver", a->driver, "aravis, v4l2 or libcamera, without --rig")
        ->check(CLI::IsMember({"aravis", "sim", "v4l2", "libcamera"}))
        ->capture_default_str();
    c->add_flag("--simulate", a->simulate, "Start the simulated GigE camera on loopback first and use it");
  }
  grab->add_option("--out", a->out, "Output image: .png, or .ppm for binary PPM")->capture_default_str();
  grab->add_option("--exposure-us", a->exposure_us, "Exposure time in microseconds");
  grab->add_option("--timeout-ms", a->timeout_ms, "How long to wait for the frame")->capture_default_str();
  list->callback([exit_code] { *exit_code = RunList(); });
  grab->callback([a, exit_code] { *exit_code = RunGrab(*a); });
  features->callback([a, exit_code] { *exit_code = RunFeatures(*a); });
}

}  // namespace phenorig::app
