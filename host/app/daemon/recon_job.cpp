#include "recon_job.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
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
          "--sparse",           ChoiceName(recon::kSparseStageNames, o.sparse),
          "--dense",            ChoiceName(recon::kDenseStepNames, o.dense),
          "--surface",          ChoiceName(recon::kSurfaceModeNames, o.surface.mode),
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

Result<std::vector<std::string>> ReconFlagsWith(const recon::ReconOptions& options, const nlohmann::json& changes) {
  std::vector<std::string> flags = ReconFlags(options);
  if (changes.is_null()) return flags;
  if (!changes.is_object()) return Fail(ErrorCode::kInvalidArgument, "reconstruction options must be an object of names and values");
  for (const auto& [name, value] : changes.items()) {
    std::string flag = "--" + name;
    std::replace(flag.begin(), flag.end(), '_', '-');
    std::string text;
    if (value.is_boolean()) text = value.get<bool>() ? "on" : "off";
    else if (value.is_number()) text = Number(value.get<double>());
    else if (value.is_string()) text = value.get<std::string>();
    else if (value.is_array())
      for (const auto& v : value) text += (text.empty() ? "" : ",") + (v.is_number() ? Number(v.get<double>()) : v.dump());
    else return Fail(ErrorCode::kInvalidArgument, "reconstruction option '" + name + "': expected a number, text, true/false or a list");
    auto at = std::find(flags.begin(), flags.end(), flag);
    if (at == flags.end() || (at - flags.begin()) % 2 != 0) {
      std::string known;
      for (size_t i = 0; i < flags.size(); i += 2) known += (known.empty() ? "" : ", ") + flags[i].substr(2);
      return Fail(ErrorCode::kInvalidArgument, "unknown reconstruction option '" + name + "' (known: " + known + ")");
    }
    *(at + 1) = text;
  }
  return flags;
}

jobs::JobSpec ReconJobSpec(const std::string& phenorig, const std::string& folder, const std::string& out_name,
                           int64_t scan_id, const std::vector<std::string>& recon_flags, const jobs::Resources& resources,
                           const std::string& species) {
  jobs::JobSpec spec;
  spec.kind = "recon";
  spec.scan_id = scan_id;
  const std::string out = (fs::path(folder) / out_name).string();
  spec.workdir = out;
  spec.log = (fs::path(out) / "job.log").string();
  std::vector<std::string> recon = {phenorig, "recon", "--scan", folder, "--out", out};
  recon.insert(recon.end(), recon_flags.begin(), recon_flags.end());
  spec.commands = {recon,
                   // Each trait's uncertainty from a bootstrap of the cloud's own errors (its scale's
                   // disagreement with the reference object, its surface noise): 30 draws give an SD
                   // to about 13 % (1 / sqrt(2 x 29)), in about a second on a rig cloud.
                   {phenorig, "traits", out + "/plant.ply", "--format", "json", "--out", out + "/traits.json", "--bootstrap",
                    "30", "--recon", out + "/recon.json"}};
  spec.results = {"recon.json", "plant.ply", "traits.json"};
  if (!species.empty()) {
    // The organ step's plant-level traits (leaf count, Haun stage, ...) with a bootstrap of
    // their own: 10 draws, each segmented afresh (some 3 s on a rig cloud), so that a count the
    // segmentation cannot hold steady says so.
    spec.commands.push_back({phenorig, "organs", out + "/plant.ply", "--species", species, "--out", out, "--format", "csv", "--bootstrap",
                             "10", "--recon", out + "/recon.json"});
    spec.results.insert(spec.results.end(), {"organs.json", "organs.ply"});
  }
  spec.resources = resources;
  return spec;
}

std::string ReprocessFolderName(int64_t job_id) { return "reprocess-" + std::to_string(job_id); }

Result<std::vector<MeasuredTrait>> ReadJobTraits(const jobs::JobSpec& spec) {
  // The results list names it (a job stored before each job had a folder of its own has it
  // under recon/).
  std::string relative = "traits.json";
  for (const auto& r : spec.results)
    if (fs::path(r).filename() == "traits.json") relative = r;
  const std::string path = (fs::path(spec.workdir) / relative).string();
  std::ifstream in(path);
  if (!in) return Fail(ErrorCode::kIo, path + ": missing (the job did not measure the plant)");
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("units") || !j["units"].is_object() || j["units"].empty())
    return Fail(ErrorCode::kInvalidArgument, path + ": incomplete (no units of the traits)");
  const nlohmann::json sd = j.value("uncertainty", nlohmann::json::object());
  std::vector<MeasuredTrait> out;
  for (const auto& [name, unit] : j["units"].items()) {
    if (!j.contains(name)) return Fail(ErrorCode::kInvalidArgument, path + ": incomplete (no value or null for " + name + ")");
    if (!j[name].is_number()) continue;
    out.push_back({name, unit.get<std::string>(), j[name].get<double>(), std::nullopt});
    if (sd.is_object() && sd.contains(name) && sd[name].is_number()) out.back().bootstrap_sd = sd[name].get<double>();
  }
  return out;
}

std::string CalibrationOfScan(const std::string& scan_folder) {
  std::ifstream in(fs::path(scan_folder) / "scan.json");
  const nlohmann::json scan = nlohmann::json::parse(in, nullptr, false);
  if (scan.is_discarded() || !scan.is_object()) return "unknown (" + scan_folder + "/scan.json unreadable)";
  const nlohmann::json camera = scan.value("camera", nlohmann::json::object());
  const nlohmann::json path = camera.value("calibration", nlohmann::json());
  if (!path.is_string()) return "unknown (the scan predates calibration records)";
  const std::string hash = camera.value("calibration_hash", std::string());
  if (hash.empty()) return path.get<std::string>();  // "none (the rig file's nominal camera)", or a scan written before hashes
  return nlohmann::json{{"path", path}, {"hash", hash}, {"rms_px", camera.value("calibration_rms_px", nlohmann::json())}}.dump();
}

namespace {

std::string UnitOfKey(const std::string& key) {
  auto ends = [&](const char* suffix) {
    const std::string x = suffix;
    return key.size() > x.size() && key.compare(key.size() - x.size(), x.size(), x) == 0;
  };
  return ends("_m2") ? "m2" : ends("_m") ? "m" : ends("_deg") ? "deg" : "1";
}

}  // namespace

Result<JobOrgans> ReadJobOrgans(const jobs::JobSpec& spec) {
  JobOrgans out;
  if (std::find(spec.results.begin(), spec.results.end(), "organs.json") == spec.results.end()) return out;
  const std::string path = (fs::path(spec.workdir) / "organs.json").string();
  std::ifstream in(path);
  if (!in) return Fail(ErrorCode::kIo, path + ": missing (the job did not find the organs)");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("plant") || !j["plant"].is_object())
    return Fail(ErrorCode::kInvalidArgument, path + ": incomplete (no plant object)");
  const nlohmann::json sd = j.value("/uncertainty/plant"_json_pointer, nlohmann::json::object());
  for (const auto& [name, value] : j["plant"].items()) {
    if (!value.is_number()) continue;
    out.plant.push_back({name, UnitOfKey(name), value.get<double>(), std::nullopt});
    if (sd.is_object() && sd.contains(name) && sd[name].is_number()) out.plant.back().bootstrap_sd = sd[name].get<double>();
  }
  // Per organ: every number it has but its instance; a leaf's stem (an instance too) as
  // stem_instance, so that a leaf's rank can be told main stem (0) from tiller.
  // A leaf's values carry the bootstrap's SD where organs.json has one for them.
  std::map<int, nlohmann::json> leaf_sd;
  for (const auto& l : j.value("/uncertainty/leaves"_json_pointer, nlohmann::json::array()))
    if (l.is_object() && l.contains("instance") && l["instance"].is_number_integer()) leaf_sd[l["instance"].get<int>()] = l;
  for (const auto& [list, organ] : {std::pair{"leaves", "leaf"}, std::pair{"stems", "stem"}}) {
    if (!j.contains(list) || !j[list].is_array()) continue;
    for (const auto& o : j[list]) {
      const int instance = o.value("instance", -1);
      const auto sd = std::string(organ) == "leaf" && leaf_sd.count(instance) ? leaf_sd.at(instance) : nlohmann::json::object();
      for (const auto& [name, value] : o.items()) {
        if (!value.is_number() || name == "instance" || name == "points") continue;
        store::OrganValue v{instance, organ, name == "stem" ? "stem_instance" : name, value.get<double>(),
                            name == "stem" ? "1" : UnitOfKey(name), std::nullopt, ""};
        if (sd.contains(name) && sd[name].is_number()) v.uncertainty = sd[name].get<double>(), v.uncertainty_source = "bootstrap";
        out.organs.push_back(std::move(v));
      }
    }
  }
  return out;
}

}  // namespace phenorig::daemon
