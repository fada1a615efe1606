// The commands that work with images (cameras, scans, reconstruction, calibration) live in a
// second program, phenorig-imaging, beside phenorig. They need OpenCV's image codecs, Aravis and
// libcamera, whose 150-odd shared libraries cost every process about 0.3 s of dynamic linking
// before main() (measured on the build machine); phenorig alone loads only what the trait engine,
// the turntable and the daemon client need, and hands these commands over by exec, arguments and
// exit status unchanged. One table names them for both programs' help.
#pragma once

#include <array>
#include <string_view>

namespace phenorig::app {

struct ImagingCommand {
  std::string_view name, description;
};

inline constexpr std::array<ImagingCommand, 4> kImagingCommands = {{
    {"camera", "Cameras: GigE Vision and USB3 Vision (Aravis), V4L2, libcamera"},
    {"acquire", "Scan the plant on the table now: one turn, a frame at every planned angle"},
    {"recon", "Reconstruct a scan folder, or photographs, into a metric plant cloud (plant.ply, recon.json)"},
    {"calibrate", "Calibrate the camera and the table axis from a scan of a chessboard on the turntable"},
}};

// The description of one of the commands above (empty for another name).
constexpr std::string_view ImagingCommandDescription(std::string_view name) {
  for (const ImagingCommand& c : kImagingCommands)
    if (c.name == name) return c.description;
  return {};
}

}  // namespace phenorig::app
