#include "drift.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>

#include "http_util.hpp"

namespace phenorig::daemon {

namespace {

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// A recon.json's quality figures, parsed once per version of the file: the status (and every
// dashboard polling it) asks for the last 20 scans' figures each time, and a stored scan's
// recon.json changes only when it is reconstructed again. Null when there is none.
nlohmann::json QualityOfFile(const std::filesystem::path& recon) {
  namespace fs = std::filesystem;
  static std::mutex mutex;
  static std::map<std::string, std::pair<fs::file_time_type, nlohmann::json>> cache;
  std::error_code ec;
  const auto stamp = fs::last_write_time(recon, ec);
  if (ec) return nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = cache.find(recon.string()); it != cache.end() && it->second.first == stamp) return it->second.second;
  }
  std::ifstream in(recon);
  if (!in) return nullptr;
  nlohmann::json q = http::QualityOf(nlohmann::json::parse(in, nullptr, false));
  std::lock_guard<std::mutex> lock(mutex);
  cache[recon.string()] = {stamp, q};
  return q;
}

}  // namespace

nlohmann::json DriftReport(RigService& service, size_t last_n) {
  namespace fs = std::filesystem;
  nlohmann::json out = {{"scans", nlohmann::json::array()}, {"warnings", nlohmann::json::array()}};
  auto scans = service.db().ListScans("");
  if (!scans) {
    out["warnings"].push_back("the scans cannot be listed: " + scans.error().message);
    return out;
  }
  std::vector<store::ScanRecord> stored;
  for (const auto& s : *scans)
    if (s.state == store::ScanState::kStored && !s.folder.empty()) stored.push_back(s);
  if (last_n > 0 && stored.size() > last_n) stored.erase(stored.begin(), stored.end() - static_cast<long>(last_n));
  std::vector<double> reference, reprojection;
  for (const auto& s : stored) {
    const nlohmann::json q = QualityOfFile(fs::path(service.options().data_dir) / s.folder / "recon" / "recon.json");
    if (!q.is_object()) continue;
    nlohmann::json row = {{"scan", s.id}, {"plant", s.plant_id}, {"created_utc", s.created_utc}};
    row["reference_disagreement"] = q.value("reference_disagreement", nlohmann::json(nullptr));
    row["reprojection_error_px"] = q.value("reprojection_error_px", nlohmann::json(nullptr));
    if (row["reference_disagreement"].is_number()) reference.push_back(row["reference_disagreement"].get<double>());
    if (row["reprojection_error_px"].is_number()) reprojection.push_back(row["reprojection_error_px"].get<double>());
    out["scans"].push_back(row);
  }
  const rig::QualityOptions& bound = service.options().rig.quality;
  char text[256];
  if (reference.size() >= 5) {
    const double latest = Median({reference.end() - 5, reference.end()});
    if (latest > bound.max_reference_disagreement) {
      std::snprintf(text, sizeof text, "the reference object reads %.1f %% off the calibration's scale over the last 5 scans "
                    "(bound %.1f %%): check the reference and recalibrate", 100 * latest, 100 * bound.max_reference_disagreement);
      out["warnings"].push_back(text);
    }
  }
  if (reprojection.size() >= 10) {
    const double first = Median({reprojection.begin(), reprojection.begin() + 5});
    const double latest = Median({reprojection.end() - 5, reprojection.end()});
    if (latest - first > bound.max_reprojection_rise_px) {
      std::snprintf(text, sizeof text, "COLMAP's reprojection error rose from %.2f px to %.2f px (bound +%.2f px): has the camera "
                    "moved? recalibrate", first, latest, bound.max_reprojection_rise_px);
      out["warnings"].push_back(text);
    }
  }
  return out;
}

}  // namespace phenorig::daemon
