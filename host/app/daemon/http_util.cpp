#include "http_util.hpp"

#include <charconv>

#include "util/printable.hpp"

namespace phenorig::daemon::http {

void Reply(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(2, ' ', false, json::error_handler_t::replace) + "\n", "application/json");
}

void SendError(httplib::Response& res, int status, const std::string& message) {
  Reply(res, status, {{"error", Printable(message, 400)}});
}

std::optional<int64_t> PathId(const httplib::Request& req, httplib::Response& res, int index, const char* what) {
  const std::string text = req.matches[index];
  int64_t id = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (ec != std::errc() || end != text.data() + text.size() || id <= 0) {
    SendError(res, 400, std::string(what) + " id '" + text + "' is not a whole number from 1 to 2^63 - 1");
    return std::nullopt;
  }
  return id;
}

int StatusFor(const Error& e) {
  switch (e.code) {
    case ErrorCode::kInvalidArgument: return 400;
    case ErrorCode::kRefused: return 409;
    case ErrorCode::kNotFound: return 404;
    case ErrorCode::kDeviceFault: return 409;  // the controller latched a fault: the rig refuses until it is cleared
    case ErrorCode::kConnection:
    case ErrorCode::kTimeout: return 503;  // the controller or camera does not answer
    default: return 500;
  }
}

std::optional<json> Body(const httplib::Request& req, httplib::Response& res) {
  if (req.body.size() > kMaxJsonBodyBytes) {
    SendError(res, 413, "the request body is " + std::to_string(req.body.size()) + " bytes; a JSON request takes at most " +
                            std::to_string(kMaxJsonBodyBytes));
    return std::nullopt;
  }
  try {
    json j = json::parse(req.body);
    if (!j.is_object()) throw json::type_error::create(302, "the body must be a JSON object", nullptr);
    return j;
  } catch (const json::exception& e) {
    SendError(res, 400, std::string("malformed JSON body: ") + e.what());
    return std::nullopt;
  }
}

std::string Field(const json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return "";
  if (!j[key].is_string()) throw json::type_error::create(302, std::string("'") + key + "' must be a string", nullptr);
  return j[key].get<std::string>();
}

bool IsSafeName(const std::string& name) {
  return !name.empty() && name.find('/') == std::string::npos && name.find("..") == std::string::npos && name[0] != '.';
}

std::string LatestWorkdir(RigService& service, int64_t scan_id) {
  auto measured = service.db().ListMeasurements(scan_id);
  auto jobs = service.db().ListJobs();
  if (!measured || !jobs || measured->empty()) return "";
  for (const auto& j : *jobs) {
    if (j.id != measured->back().job_id) continue;
    const json spec = json::parse(j.spec, nullptr, false);  // only that job's: a season holds thousands
    return spec.is_object() ? spec.value("workdir", "") : "";
  }
  return "";
}

json PlantJson(const store::Plant& p) {
  return {{"id", p.id}, {"barcode", p.barcode}, {"genotype", p.genotype}, {"treatment", p.treatment},
          {"pot", p.pot}, {"sowing_date", p.sowing_date}, {"stage", p.stage}, {"group", p.group}, {"species", p.species}};
}

json JobJson(const store::Job& j) {
  return {{"id", j.id},         {"kind", j.kind},           {"scan", j.scan_id},          {"state", store::JobStateName(j.state)},
          {"attempts", j.attempts}, {"error", j.error},     {"backend", j.backend},       {"backend_id", j.backend_id},
          {"reason", j.reason}};
}

json ScanJson(const store::ScanRecord& s) {
  return {{"id", s.id}, {"plant", s.plant_id}, {"stage", s.stage}, {"state", store::ScanStateName(s.state)},
          {"reason", s.reason}, {"folder", s.folder}, {"images_planned", s.images_planned},
          {"images_taken", s.images_taken}, {"created_utc", s.created_utc}, {"updated_utc", s.updated_utc}, {"acquired_utc", s.acquired_utc},
          {"missed", s.missed}};
}

// The figures that say how far a scan's reconstruction can be trusted, from its recon.json:
// frames registered, the reference object's agreement with the calibration, COLMAP's
// reprojection error, and the self-check against the frames (coverage, suspect and why).
json QualityOf(const json& recon) {
  if (!recon.is_object()) return nullptr;
  json q = json::object();
  auto copy = [&](const char* key, const json& from, const char* name) {
    if (from.is_object() && from.contains(name)) q[key] = from[name];
  };
  copy("images_registered", recon, "images_registered");
  copy("images_total", recon, "images_total");
  if (recon.contains("scale")) {
    copy("reference_disagreement", recon["scale"], "disagreement");
    copy("scale_warning", recon["scale"], "warning");
  }
  if (recon.contains("colmap")) copy("reprojection_error_px", recon["colmap"], "mean_reprojection_error_px");
  if (recon.contains("self_check")) {
    const json& c = recon["self_check"];
    copy("silhouette_coverage", c, "coverage");
    copy("outside_share", c, "outside_share");
    copy("suspect", c, "suspect");
    copy("suspect_reason", c, "reason");
    copy("warnings", c, "warnings");
  }
  if (recon.contains("failure")) q["failure"] = recon["failure"];
  return q;
}

}  // namespace phenorig::daemon::http
