#include "rig_file.hpp"

#include <cmath>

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
  if (trigger != "hardware" && trigger != "stop-and-shoot")
    Bad(where, "acquisition.trigger must be \"hardware\" or \"stop-and-shoot\", not \"" + trigger + "\"");
  if (!(settle_s >= 0 && settle_s <= 60)) Bad(where, "acquisition.settle_s must be 0 to 60");
}

void CameraOptions::Check(const std::string& where) const {
  if (driver != "sim" && driver != "aravis" && driver != "v4l2" && driver != "libcamera")
    Bad(where, "camera.driver must be sim, aravis, v4l2 or libcamera, not \"" + driver + "\"");
  if (width < 16 || width > 16384 || height < 16 || height > 16384) Bad(where, "camera.width and height must be 16 to 16384");
  if (!(exposure_us > 0)) Bad(where, "camera.exposure_us must be positive");
  if (!(focal_px > 10 && focal_px < 1e6)) Bad(where, "camera.focal_px must be 10 to 1e6 pixels");
  if (cx_px >= width || cy_px >= height) Bad(where, "camera.cx_px and cy_px must lie inside the image");
  if (!(distance_m > 0.05 && distance_m < 100)) Bad(where, "camera.distance_m must be 0.05 to 100 m");
  if (!(std::abs(look_at_height_m) < 10)) Bad(where, "camera.look_at_height_m must be within 10 m of the pot rim");
}

void ReferenceObject::Check(const std::string& where) const {
  if (shape != "sphere" && shape != "cube" && shape != "cylinder")
    Bad(where, "reference.shape must be sphere, cube or cylinder, not \"" + shape + "\"");
  if (!(size_m > 0.001 && size_m < 1)) Bad(where, "reference.size_m must be between 0.001 and 1 m");
  if (colour_rgb.size() != 3) Bad(where, "reference.colour_rgb must be three numbers 0-255");
  for (double c : colour_rgb)
    if (c < 0 || c > 255) Bad(where, "reference.colour_rgb values must be 0-255");
}

RigFile LoadRigFile(const std::string& path) {
  TomlDocument doc(path);
  TomlReader root = doc.Root();
  RigFile rig;
  rig.path = path;
  if (auto r = root.Table("rig")) {
    r->Read("name", rig.name);
    r->Finish();
  }
  if (auto t = root.Table("turntable")) ReadTurntable(*t, rig.turntable);
  if (auto a = root.Table("acquisition")) {
    a->Read("images_vegetative", rig.acquisition.images_vegetative);
    a->Read("images_reproductive", rig.acquisition.images_reproductive);
    a->Read("camera_elevation_deg", rig.acquisition.camera_elevation_deg);
    a->Read("trigger", rig.acquisition.trigger);
    a->Read("settle_s", rig.acquisition.settle_s);
    a->Finish();
  }
  if (auto c = root.Table("camera")) {
    c->Read("driver", rig.camera.driver);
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
    c->Finish();
  }
  if (auto r = root.Table("reference")) {
    r->Read("shape", rig.reference.shape);
    r->Read("size_m", rig.reference.size_m);
    r->Read("colour_rgb", rig.reference.colour_rgb);
    r->Finish();
  }
  root.Finish();
  rig.turntable.Check(path);
  rig.acquisition.Check(path);
  rig.camera.Check(path);
  rig.reference.Check(path);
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
