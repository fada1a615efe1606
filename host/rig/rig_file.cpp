#include "rig_file.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "util/atomic_file.hpp"

namespace phenorig::rig {

namespace {

[[noreturn]] void Bad(const std::string& where, const std::string& message) { throw ConfigError(where + ": " + message); }

void ReadTurntable(TomlReader t, TurntableOptions& o) {
  t.Read("connect", o.connect);
  t.Read("timeout_ms", o.timeout_ms);
  t.Read("retries", o.retries);
  t.Read("rpm", o.rpm);
  t.Read("watchdog_ms", o.watchdog_ms);
  if (auto p = t.Table("profile")) {
    p->Read("identify", o.profile.identify);
    for (const std::string& key : p->Keys()) {
      if (key == "identify") continue;
      if (auto ok = o.profile.Override(key, p->ReadScalarAsString(key)); !ok) p->Fail(key, ok.error().message);
    }
    p->Finish();
  }
  t.Finish();
}

}  // namespace

void TurntableOptions::Check(const std::string& where) const {
  if (auto ep = plc::ParseEndpoint(connect); !ep) Bad(where, "turntable.connect: " + ep.error().message);
  if (timeout_ms < 10 || timeout_ms > 60000) Bad(where, "turntable.timeout_ms must be 10 to 60000");
  if (retries < 0 || retries > 20) Bad(where, "turntable.retries must be 0 to 20");
  if (!(rpm >= 0.1 && rpm <= 3.0)) Bad(where, "turntable.rpm must be 0.1 to 3.0 (the controller's range)");
  if (watchdog_ms < 0 || watchdog_ms > 60000) Bad(where, "turntable.watchdog_ms must be 0 (off) to 60000");
}

void AcquisitionOptions::Check(const std::string& where) const {
  if (images_vegetative < 1 || images_vegetative > 720) Bad(where, "acquisition.images_vegetative must be 1 to 720");
  if (images_reproductive < 1 || images_reproductive > 720) Bad(where, "acquisition.images_reproductive must be 1 to 720");
  if (!(camera_elevation_deg >= -90 && camera_elevation_deg <= 90))
    Bad(where, "acquisition.camera_elevation_deg must be -90 to 90");
  if (!(settle_s >= 0 && settle_s <= 60)) Bad(where, "acquisition.settle_s must be 0 to 60");
}

void CameraOptions::Check(const std::string& where) const {
  static const char* const kFormats[] = {"RGB8", "Mono8", "BayerRG8", "BayerGR8", "BayerGB8", "BayerBG8", "YUYV"};
  if (std::find(std::begin(kFormats), std::end(kFormats), pixel_format) == std::end(kFormats))
    Bad(where, "camera.pixel_format must be RGB8, Mono8, BayerRG8, BayerGR8, BayerGB8, BayerBG8 or YUYV, not \"" +
                   pixel_format + "\"");
  if (width < 16 || width > 16384 || height < 16 || height > 16384) Bad(where, "camera.width and height must be 16 to 16384");
  if (!(exposure_us > 0)) Bad(where, "camera.exposure_us must be positive");
  if (!(focal_px > 10 && focal_px < 1e6)) Bad(where, "camera.focal_px must be 10 to 1e6 pixels");
  if (cx_px >= width || cy_px >= height) Bad(where, "camera.cx_px and cy_px must lie inside the image");
  if (!(distance_m > 0.05 && distance_m < 100)) Bad(where, "camera.distance_m must be 0.05 to 100 m");
  if (!(std::abs(look_at_height_m) < 10)) Bad(where, "camera.look_at_height_m must be within 10 m of the pot rim");
}

void ReferenceObject::Check(const std::string& where) const {
  // Reconstruction measures the reference by its limb in every view, which only a sphere shows
  // the same from every side.
  if (shape != "sphere")
    Bad(where, "reference.shape must be \"sphere\" (the only shape reconstruction measures: its outline is a disc "
               "in every view), not \"" + shape + "\"");
  if (!(size_m > 0.001 && size_m < 1)) Bad(where, "reference.size_m must be between 0.001 and 1 m");
  if (colour_rgb.size() != 3) Bad(where, "reference.colour_rgb must be three numbers 0-255");
  for (double c : colour_rgb)
    if (c < 0 || c > 255) Bad(where, "reference.colour_rgb values must be 0-255");
}

double PlantOptions::BaseTemperatureC() const {
  if (!std::isnan(base_temperature_c)) return base_temperature_c;
  if (species == "wheat") return 0;
  if (species == "cotton") return 15.6;
  return 10;
}

double PlantOptions::BaseTemperatureFor(const std::string& plant_species) const {
  if (plant_species.empty()) return BaseTemperatureC();
  return PlantOptions{plant_species, std::numeric_limits<double>::quiet_NaN()}.BaseTemperatureC();
}

void QualityOptions::Check(const std::string& where) const {
  if (!(max_reference_disagreement > 0 && max_reference_disagreement < 0.5)) Bad(where, "quality.max_reference_disagreement must be between 0 and 0.5");
  if (!(max_reprojection_rise_px > 0 && max_reprojection_rise_px < 100)) Bad(where, "quality.max_reprojection_rise_px must be between 0 and 100");
}

void ClimateOptions::Check(const std::string& where) const {
  if (sample_interval_s != 0 && !(sample_interval_s >= 10 && sample_interval_s <= 86400))
    Bad(where, "climate.sample_interval_s must be 0 (off) or 10 to 86400");
  if (!(utc_offset_h >= -14 && utc_offset_h <= 14)) Bad(where, "climate.utc_offset_h must be -14 to 14");
}

void PlantOptions::Check(const std::string& where) const {
  if (!std::isnan(base_temperature_c) && !(base_temperature_c >= -10 && base_temperature_c <= 40))
    Bad(where, "plant.base_temperature_c must be -10 to 40 degrees C");
  if (!species.empty() && !IsKnownSpecies(species)) Bad(where, "plant.species '" + species + "' is not one of " + SpeciesList());
}

bool PlantOptions::IsKnownSpecies(const std::string& name) {
  return std::find(kSpeciesNames.begin(), kSpeciesNames.end(), name) != kSpeciesNames.end();
}

std::string PlantOptions::SpeciesList() {
  std::string names;
  for (const char* n : kSpeciesNames) names += std::string(names.empty() ? "" : ", ") + n;
  return names;
}

void JobsOptions::Check(const std::string& where) const {
  if (cpus < 1 || cpus > 1024) Bad(where, "jobs.cpus must be 1 to 1024");
  if (memory_mb < 64 || memory_mb > (1 << 24)) Bad(where, "jobs.memory_mb must be 64 to 16777216");
  if (time_limit_min < 1 || time_limit_min > 43200) Bad(where, "jobs.time_limit_min must be 1 to 43200 (30 days)");
  if (max_attempts < 1 || max_attempts > 20) Bad(where, "jobs.max_attempts must be 1 to 20");
  if (slots < 1 || slots > 100000) Bad(where, "jobs.slots must be 1 to 100000");
  if (cluster_phenorig.empty()) Bad(where, "jobs.cluster_phenorig must name the CLI on the nodes");
}

Calibration LoadCalibrationFile(const std::string& path) {
  TomlDocument doc(path);
  TomlReader root = doc.Root();
  Calibration c;
  c.path = path;
  auto intrinsics = root.Table("intrinsics");
  auto extrinsics = root.Table("extrinsics");
  if (!intrinsics || !extrinsics) throw ConfigError(path + ": a calibration file needs [intrinsics] and [extrinsics]");
  intrinsics->Read("width", c.width);
  intrinsics->Read("height", c.height);
  intrinsics->Read("fx", c.fx);
  intrinsics->Read("fy", c.fy);
  intrinsics->Read("cx", c.cx);
  intrinsics->Read("cy", c.cy);
  intrinsics->Read("distortion", c.distortion);
  intrinsics->Read("rms_px", c.rms_px);
  intrinsics->Finish();
  extrinsics->Read("world_to_camera", c.world_to_camera);
  extrinsics->Read("source", c.source);
  extrinsics->Finish();
  root.Finish();
  if (c.width < 16 || c.height < 16) throw ConfigError(path + ": [intrinsics] width and height must be given (16 or more)");
  if (!(c.fx > 10 && c.fy > 10)) throw ConfigError(path + ": [intrinsics] fx and fy must be positive focal lengths in pixels");
  if (c.distortion.size() != 4) throw ConfigError(path + ": [intrinsics] distortion must be [k1, k2, p1, p2]");
  if (c.world_to_camera.size() != 12)
    throw ConfigError(path + ": [extrinsics] world_to_camera must be 12 numbers (row-major 3x4 [R | t])");
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = c.world_to_camera[i * 4 + j];
  if (!((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-4 && r.determinant() > 0))
    throw ConfigError(path + ": [extrinsics] world_to_camera's 3x3 part is not a rotation");
  return c;
}

Result<void> WriteCalibrationFile(const std::string& path, const Calibration& c) {
  std::ostringstream s;
  s.precision(10);
  s << "# Written by phenorig calibrate from " << c.source << "\n"
    << "# The rig file names this file as [camera] calibration = \"...\".\n\n"
    << "[intrinsics]\nwidth = " << c.width << "\nheight = " << c.height << "\nfx = " << c.fx << "\nfy = " << c.fy
    << "\ncx = " << c.cx << "\ncy = " << c.cy << "\ndistortion = [" << c.distortion[0] << ", " << c.distortion[1] << ", "
    << c.distortion[2] << ", " << c.distortion[3] << "]  # k1, k2, p1, p2 (OpenCV)\nrms_px = " << c.rms_px << "\n\n"
    << "[extrinsics]\n# world (the table frame at angle 0: z up the axis, z = 0 at the pot rim) to camera, row-major [R | t]\n"
    << "world_to_camera = [";
  for (size_t i = 0; i < c.world_to_camera.size(); ++i) s << (i ? ", " : "") << c.world_to_camera[i];
  s << "]\nsource = \"" << c.source << "\"\n";
  return WriteFileAtomically(path, s.str());
}

RigFile LoadRigFile(const std::string& path) {
  const TomlDocument doc(path);
  return RigFromToml(path, doc);
}

Result<RigFile> ReadRigFile(const std::string& path) {
  try {
    return LoadRigFile(path);
  } catch (const ConfigError& e) {
    return Fail(ErrorCode::kInvalidArgument, e.what());
  }
}

RigFile ParseRigFile(const std::string& path, std::string_view text) {
  const TomlDocument doc(path, text);
  return RigFromToml(path, doc);
}

RigFile RigFromToml(const std::string& path, const TomlDocument& doc) {
  if (doc.Empty()) throw ConfigError(path + ": no settings in it (a rig file has at least [turntable] and [camera])");
  TomlReader root = doc.Root();
  RigFile rig;
  rig.path = path;
  rig.name = std::filesystem::path(path).stem().string();
  if (auto r = root.Table("rig")) {
    r->Read("name", rig.name);
    r->Finish();
    if (rig.name.empty()) r->Fail("name", "must not be empty");
  }
  const bool has_turntable = root.Table("turntable").has_value(), has_camera = root.Table("camera").has_value();
  if (auto t = root.Table("turntable")) ReadTurntable(*t, rig.turntable);
  if (auto a = root.Table("acquisition")) {
    a->Read("images_vegetative", rig.acquisition.images_vegetative);
    a->Read("images_reproductive", rig.acquisition.images_reproductive);
    a->Read("camera_elevation_deg", rig.acquisition.camera_elevation_deg);
    a->ReadChoice("trigger", rig.acquisition.trigger, AcquisitionOptions::kTriggerNames);
    a->Read("settle_s", rig.acquisition.settle_s);
    a->Finish();
  }
  if (auto c = root.Table("camera")) {
    c->ReadChoice("driver", rig.camera.driver, CameraOptions::kDriverNames);
    c->Read("id", rig.camera.id);
    c->Read("width", rig.camera.width);
    c->Read("height", rig.camera.height);
    c->Read("exposure_us", rig.camera.exposure_us);
    c->Read("gain_db", rig.camera.gain_db);
    c->Read("pixel_format", rig.camera.pixel_format);
    c->Read("focal_px", rig.camera.focal_px);
    c->Read("cx_px", rig.camera.cx_px);
    c->Read("cy_px", rig.camera.cy_px);
    c->Read("distance_m", rig.camera.distance_m);
    c->Read("look_at_height_m", rig.camera.look_at_height_m);
    c->Read("calibration", rig.camera.calibration);
    c->Finish();
    if (!rig.camera.calibration.empty()) {
      const std::filesystem::path file(rig.camera.calibration);
      const std::string resolved =
          file.is_absolute() ? file.string() : (std::filesystem::path(path).parent_path() / file).string();
      rig.camera.calibrated = LoadCalibrationFile(resolved);
    }
  }
  if (auto r = root.Table("reference")) {
    r->Read("shape", rig.reference.shape);
    r->Read("size_m", rig.reference.size_m);
    r->Read("colour_rgb", rig.reference.colour_rgb);
    r->Finish();
  }
  if (auto p = root.Table("plant")) {
    p->Read("species", rig.plant.species);
    p->Read("base_temperature_c", rig.plant.base_temperature_c);
    p->Finish();
  }
  if (auto q = root.Table("quality")) {
    q->Read("max_reference_disagreement", rig.quality.max_reference_disagreement);
    q->Read("max_reprojection_rise_px", rig.quality.max_reprojection_rise_px);
    q->Finish();
  }
  if (auto c = root.Table("climate")) {
    c->Read("sample_interval_s", rig.climate.sample_interval_s);
    c->Read("utc_offset_h", rig.climate.utc_offset_h);
    c->Finish();
  }
  if (auto j = root.Table("jobs")) {
    j->ReadChoice("backend", rig.jobs.backend, JobsOptions::kBackendNames);
    j->Read("cpus", rig.jobs.cpus);
    j->Read("memory_mb", rig.jobs.memory_mb);
    j->Read("time_limit_min", rig.jobs.time_limit_min);
    j->Read("partition", rig.jobs.partition);
    j->Read("account", rig.jobs.account);
    j->Read("max_attempts", rig.jobs.max_attempts);
    j->Read("slots", rig.jobs.slots);
    j->Read("cluster_phenorig", rig.jobs.cluster_phenorig);
    j->Read("cluster_data_path", rig.jobs.cluster_data_path);
    j->Finish();
  }
  root.Finish();
  rig.jobs.Check(path);
  rig.plant.Check(path);
  rig.climate.Check(path);
  rig.quality.Check(path);
  rig.turntable.Check(path);
  rig.acquisition.Check(path);
  rig.camera.Check(path);
  rig.reference.Check(path);
  // Every program that takes a rig file drives the table or the camera, and their defaults do
  // not describe any real rig: a file without either section is not a rig file, or was cut short.
  for (const auto& [present, section] : {std::pair{has_turntable, "turntable"}, std::pair{has_camera, "camera"}})
    if (!present) throw ConfigError(path + ": no [" + section + "] section (every rig file has [turntable] and [camera]; truncated file?)");
  return rig;
}

Result<plc::ClientOptions> TurntableClientOptions(const RigFile& rig) {
  auto ep = plc::ParseEndpoint(rig.turntable.connect);
  if (!ep) return Fail(ep.error().code, rig.path + ": turntable.connect: " + ep.error().message);
  plc::ClientOptions opts;
  opts.endpoint = *ep;
  opts.profile = rig.turntable.profile;
  opts.timeout_ms = rig.turntable.timeout_ms;
  opts.retries = rig.turntable.retries;
  return opts;
}

}  // namespace phenorig::rig
