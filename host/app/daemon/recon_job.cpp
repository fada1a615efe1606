#include "recon_job.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace phenorig::daemon {

namespace fs = std::filesystem;

namespace {
std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}
}  // namespace

std::vector<std::string> ReconFlags(const recon::ReconOptions& o) {
  const auto& rgb = o.segmentation.reference_rgb;
  return {"--reference-size-m", Number(o.reference_size_m),
          "--reference-rgb",    Number(rgb[0]) + "," + Number(rgb[1]) + "," + Number(rgb[2]),
          "--sparse",           o.sparse,
          "--dense",            o.dense,
          "--voxel-mm",         Number(o.carving.voxel_m * 1000),
          "--photo-consistency", o.carving.photo.enabled ? "on" : "off",
          "--min-empty-views",  std::to_string(o.carving.min_empty_views),
          "--photo-ncc-min",    Number(o.carving.photo.ncc_min),
          "--volume-radius-m",  Number(o.carving.radius_m),
          "--volume-z-min-m",   Number(o.carving.z_min_m),
          "--volume-z-max-m",   Number(o.carving.z_max_m),
          "--min-coverage",     Number(o.self_check.min_coverage),
          "--threads",          std::to_string(o.colmap.threads),
          "--max-features",     std::to_string(o.colmap.max_features)};
}

jobs::JobSpec ReconJobSpec(const std::string& phenorig, const std::string& folder, int64_t scan_id,
                           const recon::ReconOptions& options, const jobs::Resources& resources) {
  jobs::JobSpec spec;
  spec.kind = "recon";
  spec.scan_id = scan_id;
  spec.workdir = folder;
  spec.log = (fs::path(folder) / "job.log").string();
  std::vector<std::string> recon = {phenorig, "recon", "--scan", folder};
  for (std::string& flag : ReconFlags(options)) recon.push_back(std::move(flag));
  const std::string out = (fs::path(folder) / "recon").string();
  spec.commands = {recon,
                   {phenorig, "traits", out + "/plant.ply", "--format", "json", "--out", out + "/traits.json"}};
  spec.results = {"recon/recon.json", "recon/plant.ply", "recon/traits.json"};
  spec.resources = resources;
  return spec;
}

Result<std::vector<MeasuredTrait>> ReadJobTraits(const std::string& folder) {
  const std::string path = (fs::path(folder) / "recon" / "traits.json").string();
  std::ifstream in(path);
  if (!in) return Fail(ErrorCode::kIo, path + ": missing (the job did not measure the plant)");
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("units") || !j["units"].is_object() || j["units"].empty())
    return Fail(ErrorCode::kInvalidArgument, path + ": incomplete (no units of the traits)");
  std::vector<MeasuredTrait> out;
  for (const auto& [name, unit] : j["units"].items()) {
    if (!j.contains(name)) return Fail(ErrorCode::kInvalidArgument, path + ": incomplete (no value or null for " + name + ")");
    if (j[name].is_number()) out.push_back({name, unit.get<std::string>(), j[name].get<double>()});
  }
  return out;
}

}  // namespace phenorig::daemon
