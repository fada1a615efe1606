// A rig file (rigs/*.toml) maps one to one onto these option structs. Each has the papers'
// defaults and a Check() that names the bad value; ReadRigFile() returns the file, line and
// column of anything wrong, including keys it does not know.
#pragma once
#include <array>
#include <optional>
#include <limits>
#include <string>
#include <vector>

#include "reference_object.hpp"
#include "plc/endpoint.hpp"
#include "plc/register_profile.hpp"
#include "plc/turntable_client.hpp"
#include "util/result.hpp"
#include "util/toml_reader.hpp"

namespace phenorig::rig {

struct TurntableOptions {
  std::string connect = "tcp://127.0.0.1:1502";  // tcp://HOST:PORT or rtu:///dev/ttyX?baud=..&parity=..
  int timeout_ms = 500;
  int retries = 3;
  double rpm = 1.2;          // the soybean rig paper's best speed: ghosting appears at 1.4 rpm
  int watchdog_ms = 3000;
  plc::RegisterProfile profile;

  void Check(const std::string& where) const;
};

struct AcquisitionOptions {
  int images_vegetative = 36;   // per turn, V stages (soybean rig paper)
  int images_reproductive = 48; // per turn, R stages
  double camera_elevation_deg = 30;
  enum class Trigger { kHardware, kStopAndShoot };
  static constexpr std::array<const char*, 2> kTriggerNames = {"hardware", "stop-and-shoot"};
  Trigger trigger = Trigger::kHardware;  // the controller's trigger line, or stop at each angle and shoot
  double settle_s = 0.5;             // stop-and-shoot: wait after each move

  void Check(const std::string& where) const;
  // Frames per turn for a growth stage: R stages (reproductive) take more.
  int ImagesFor(const std::string& stage) const {
    const bool reproductive = !stage.empty() && (stage[0] == 'R' || stage[0] == 'r');
    return reproductive ? images_reproductive : images_vegetative;
  }
};

// What `phenorig calibrate` measured (a calibration file, named by [camera] calibration):
// intrinsics at width x height, lens distortion (OpenCV's k1, k2, p1, p2), and the camera's pose
// relative to the table at angle 0 (row-major 3x4 [R | t], world to camera, metres).
struct Calibration {
  std::string path;
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::vector<double> distortion = {0, 0, 0, 0};
  std::vector<double> world_to_camera;  // 12 numbers
  double rms_px = 0;                    // the calibration's reprojection error
  std::string source;                   // what it was computed from, for the record
};

// Reads one (relative paths are the caller's to resolve); ConfigError names the file and key.
Calibration LoadCalibrationFile(const std::string& path);
// Writes one atomically, with a comment saying what it came from.
Result<void> WriteCalibrationFile(const std::string& path, const Calibration& calibration);

struct CameraOptions {
  // The camera's driver: sim and aravis are GigE Vision (Aravis; sim its fake camera), v4l2 and
  // libcamera local cameras.
  enum class Driver { kSim, kAravis, kV4l2, kLibcamera };
  static constexpr std::array<const char*, 4> kDriverNames = {"sim", "aravis", "v4l2", "libcamera"};
  Driver driver = Driver::kSim;
  const char* driver_name() const { return kDriverNames[static_cast<size_t>(driver)]; }
  std::string id;              // device id, serial or address; empty takes the first found
  int width = 1280;
  int height = 1024;
  double exposure_us = 10000;
  double gain_db = 0;
  std::string pixel_format = "RGB8";
  // Intrinsics (until `phenorig calibrate` writes measured ones): focal length and principal
  // point in pixels at width x height; a negative principal point means the image centre.
  double focal_px = 1500;
  double cx_px = -1, cy_px = -1;
  // Placement: distance from the look-at point on the table axis, and that point's height above
  // the pot rim (the elevation is acquisition.camera_elevation_deg).
  double distance_m = 1.4;
  double look_at_height_m = 0.12;
  // A calibration file (relative to the rig file) replaces the nominal intrinsics and placement.
  std::string calibration;
  std::optional<Calibration> calibrated;

  void Check(const std::string& where) const;
};

// [jobs]: where the daemon's reconstruction jobs run. "local": a process of its own on this
// machine, one at a time. "slurm": a Slurm cluster, the scan folders on storage it sees
// (`cluster_data_path`: the daemon's data folder as the nodes mount it; empty: the same path).
struct JobsOptions {
  enum class Backend { kLocal, kSlurm };
  static constexpr std::array<const char*, 2> kBackendNames = {"local", "slurm"};
  Backend backend = Backend::kLocal;
  int cpus = 2;
  int memory_mb = 4096;
  int time_limit_min = 60;
  std::string partition, account;   // Slurm's; empty: the cluster's defaults
  int max_attempts = 3;             // a job the cluster lost (scancel, node failure, time limit) runs again until this many
  int slots = 64;                   // Slurm: jobs in flight at once
  std::string cluster_phenorig = "phenorig";  // the CLI as the nodes find it
  std::string cluster_data_path;

  void Check(const std::string& where) const;
};

// [plant]: what grows on this rig. `species` names the organ settings the daemon's jobs measure
// organs with (soybean, cotton, wheat, maize, sorghum or generic); empty: no organ step.
// `base_temperature_c` is the species' base temperature for thermal time (default: wheat 0,
// soybean, maize, sorghum and generic 10, cotton 15.6 degrees C).
struct PlantOptions {
  static constexpr std::array<const char*, 6> kSpeciesNames = {"soybean", "cotton", "wheat", "maize", "sorghum", "generic"};
  std::string species;
  double base_temperature_c = std::numeric_limits<double>::quiet_NaN();  // NaN: the species' default

  double BaseTemperatureC() const;
  // A plant's base: its own species' default where the registry names one (a mixed trial),
  // else the rig's (as set, or its species' default).
  double BaseTemperatureFor(const std::string& plant_species) const;
  void Check(const std::string& where) const;
  static bool IsKnownSpecies(const std::string& name);
  static std::string SpeciesList();  // "soybean, cotton, ...", for messages
};

// [quality]: when the rig's own figures drift, scan by scan: the reference object's measured size
// against the calibration's scale, and COLMAP's reprojection error against the first scans'.
struct QualityOptions {
  double max_reference_disagreement = 0.02;  // the median of the last 5 scans' |scale - 1|
  double max_reprojection_rise_px = 0.5;     // the last 5 scans' median over the first 5's

  void Check(const std::string& where) const;
};

// [climate]: the controller's air sensor, sampled by phenorigd into its climate log.
struct ClimateOptions {
  double sample_interval_s = 300;  // 0: not sampled
  double utc_offset_h = 0;         // where the site's days begin, for daily thermal time

  void Check(const std::string& where) const;
};

struct RigFile {
  std::string path;
  std::string name;
  PlantOptions plant;
  ClimateOptions climate;
  QualityOptions quality;
  TurntableOptions turntable;
  AcquisitionOptions acquisition;
  CameraOptions camera;
  ReferenceObject reference;
  JobsOptions jobs;
};

// A rig file read and checked, or the first thing wrong with it in one line naming the file,
// line and column (ErrorCode::kInvalidArgument): what every program calls.
Result<RigFile> ReadRigFile(const std::string& path);
// The same, throwing ConfigError instead (for tests, whose failures print it).
RigFile LoadRigFile(const std::string& path);
// The same for a rig file's text in memory (`path` names it and anchors a relative calibration).
RigFile ParseRigFile(const std::string& path, std::string_view text);
RigFile RigFromToml(const std::string& path, const TomlDocument& doc);

// The Modbus client's options from [turntable]: endpoint, register profile, timeout, retries.
Result<plc::ClientOptions> TurntableClientOptions(const RigFile& rig);

}  // namespace phenorig::rig
