// The scans: list, one with its quality and measurements, start, cancel, its organs; and the
// weekly schedules that start them.
#include "http_routes.hpp"
#include "http_util.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "sched/schedule.hpp"

namespace phenorig::daemon {
using namespace http;
namespace fs = std::filesystem;

void InstallScanRoutes(httplib::Server& server, RigService& service) {
  server.Get("/api/scans", [&](const httplib::Request& req, httplib::Response& res) {
    auto scans = service.db().ListScans(req.get_param_value("plant"));
    if (!scans) return SendError(res, 500, scans.error().message);
    json out = json::array();
    for (const auto& s : *scans) out.push_back(ScanJson(s));
    Reply(res, 200, out);
  });
  server.Get(R"(/api/scans/(\d+))", [&](const httplib::Request& req, httplib::Response& res) {
    const auto path_id = PathId(req, res, 1, "scan");
    if (!path_id) return;
    const int64_t id = *path_id;
    auto scan = service.db().GetScan(id);
    if (!scan) return SendError(res, 500, scan.error().message);
    if (!*scan) return SendError(res, 404, "no scan " + std::to_string(id));
    json out = ScanJson(**scan);
    if (auto traits = service.db().QueryTraits({(*scan)->plant_id, "", "", ""})) {
      json t = json::object(), u = json::object();
      for (const auto& row : *traits) {
        if (row.scan_id != id) continue;
        t[row.name] = row.value;
        if (row.uncertainty) u[row.name] = {{"sd", row.uncertainty->sd}, {"source", row.uncertainty->source}};
      }
      out["traits"] = t;
      out["uncertainty"] = u;  // trait: one standard deviation in its unit, and where it came from
    }
    // Every measurement of the scan, latest last: which job, program and options made each.
    if (auto measured = service.db().ListMeasurements(id)) {
      json m = json::array();
      for (const auto& row : *measured) {
        json options = json::parse(row.options, nullptr, false);  // a job's specification; older rows hold a sentence
        if (options.is_discarded()) options = row.options;
        json calibration = json::parse(row.calibration, nullptr, false);  // {path, hash, rms_px}, or a sentence
        if (calibration.is_discarded() || !calibration.is_object()) calibration = row.calibration;
        m.push_back({{"id", row.id}, {"job", row.job_id}, {"program_version", row.program_version},
                     {"created_utc", row.created_utc}, {"options", options}, {"calibration", calibration}});
      }
      out["measurements"] = m;
    }
    if (auto jobs = service.db().ListJobs())
      for (const auto& j : *jobs)
        if (j.scan_id == id) out["jobs"].push_back(JobJson(j));
    const fs::path recon = fs::path(service.options().data_dir) / (*scan)->folder / "recon" / "recon.json";
    if (!(*scan)->folder.empty() && fs::exists(recon)) {
      std::ifstream in(recon);
      out["recon"] = json::parse(in, nullptr, false);
      out["quality"] = QualityOf(out["recon"]);
    }
    Reply(res, 200, out);
  });
  server.Post("/api/scans", [&](const httplib::Request& req, httplib::Response& res) {
    auto body = Body(req, res);
    if (!body) return;
    std::string plant, stage;
    try {
      plant = Field(*body, "plant");
      stage = Field(*body, "stage");
    } catch (const json::exception& e) {
      return SendError(res, 400, e.what());
    }
    if (plant.empty()) return SendError(res, 400, "say which plant: {\"plant\": \"ID\"}");
    auto id = service.StartScan(plant, stage);
    if (!id) return SendError(res, StatusFor(id.error()), id.error().message);
    Reply(res, 202, {{"id", *id}, {"state", "queued"}});
  });
  server.Post(R"(/api/scans/(\d+)/cancel)", [&](const httplib::Request& req, httplib::Response& res) {
    const auto path_id = PathId(req, res, 1, "scan");
    if (!path_id) return;
    const int64_t id = *path_id;
    if (auto ok = service.CancelScan(id); !ok)
      return SendError(res, StatusFor(ok.error()), ok.error().message);
    Reply(res, 202, {{"id", id}, {"cancelling", true}});
  });
  // A scan's organs from its latest measurement: each organ with its traits, and the labelled
  // cloud's address.
  server.Get(R"(/api/scans/(\d+)/organs)", [&](const httplib::Request& req, httplib::Response& res) {
    const auto path_id = PathId(req, res, 1, "scan");
    if (!path_id) return;
    auto scan = service.db().GetScan(*path_id);
    if (!scan) return SendError(res, 500, scan.error().message);
    if (!*scan) return SendError(res, 404, "no scan " + std::to_string(*path_id));
    auto rows = service.db().QueryOrgans({(*scan)->plant_id, "", "", ""});
    if (!rows) return SendError(res, 500, rows.error().message);
    json organs = json::array();
    std::map<std::pair<std::string, int>, size_t> at;
    for (const auto& r : *rows) {
      if (r.scan_id != *path_id) continue;
      const auto key = std::pair{r.value.organ, r.value.instance};
      if (!at.count(key)) {
        at[key] = organs.size();
        organs.push_back({{"organ", r.value.organ}, {"instance", r.value.instance}, {"traits", json::object()}});
      }
      organs[at[key]]["traits"][r.value.name] = r.value.value;
      if (r.value.uncertainty) {
        organs[at[key]]["uncertainty"][r.value.name] = *r.value.uncertainty;  // one SD, in its unit
        organs[at[key]]["uncertainty_source"][r.value.name] = r.value.uncertainty_source;
      }
    }
    if (organs.empty()) return SendError(res, 404, "scan " + std::to_string(*path_id) + " has no organs (is [plant] species set in the rig file?)");
    Reply(res, 200, {{"scan", *path_id}, {"organs", organs}, {"cloud", "/api/scans/" + std::to_string(*path_id) + "/organs.ply"}});
  });
  // The labelled cloud (organs.ply) of the scan's latest measurement.
  server.Get(R"(/api/scans/(\d+)/organs\.ply)", [&](const httplib::Request& req, httplib::Response& res) {
    const auto path_id = PathId(req, res, 1, "scan");
    if (!path_id) return;
    const std::string workdir = LatestWorkdir(service, *path_id);
    std::ifstream in(fs::path(workdir) / "organs.ply", std::ios::binary);
    if (workdir.empty() || !in) return SendError(res, 404, "scan " + std::to_string(*path_id) + " has no labelled organ cloud");
    std::stringstream data;
    data << in.rdbuf();
    res.set_content(data.str(), "application/octet-stream");
  });

  server.Get("/api/schedules", [&](const httplib::Request&, httplib::Response& res) {
    auto list = service.db().ListSchedules();
    if (!list) return SendError(res, 500, list.error().message);
    json out = json::array();
    for (const auto& sc : *list) {
      char at[16];
      std::snprintf(at, sizeof at, "%02d:%02d", sc.minute_of_day / 60, sc.minute_of_day % 60);
      static const char* days[] = {"sun", "mon", "tue", "wed", "thu", "fri", "sat"};
      json j = {{"id", sc.id}, {"name", sc.name}, {"plants", sc.plants}, {"groups", sc.groups}, {"checked_utc", sc.checked_utc}};
      if (sc.weekday >= 0) j["weekly"] = days[sc.weekday], j["at"] = at;
      else j["once"] = sc.once_local;
      out.push_back(j);
    }
    Reply(res, 200, out);
  });
  server.Post("/api/schedules", [&](const httplib::Request& req, httplib::Response& res) {
    auto body = Body(req, res);
    if (!body) return;
    sched::Schedule sc;
    try {
      sc.name = Field(*body, "name");
      for (const char* key : {"plants", "groups"}) {
        if (!body->contains(key)) continue;
        if (!(*body)[key].is_array()) return SendError(res, 400, std::string("'") + key + "' must be a list of names");
        for (const auto& name : (*body)[key]) (key[0] == 'p' ? sc.plants : sc.groups).push_back(name.get<std::string>());
      }
      const std::string weekly = Field(*body, "weekly"), at = Field(*body, "at");
      sc.once_local = Field(*body, "once");
      if (!weekly.empty()) {
        auto d = sched::ParseWeekday(weekly);
        if (!d) return SendError(res, 400, "'weekly' must be a weekday (mon .. sun), not '" + weekly + "'");
        sc.weekday = *d;
        auto m = sched::ParseTimeOfDay(at.empty() ? "09:00" : at);
        if (!m) return SendError(res, 400, "'at' must be HH:MM, not '" + at + "'");
        sc.minute_of_day = *m;
      }
    } catch (const json::exception& e) {
      return SendError(res, 400, e.what());
    }
    auto id = service.db().AddSchedule(sc);
    if (!id) return SendError(res, StatusFor(id.error()), id.error().message);
    Reply(res, 201, {{"id", *id}});
  });
  server.Delete(R"(/api/schedules/(\d+))", [&](const httplib::Request& req, httplib::Response& res) {
    const auto id = PathId(req, res, 1, "schedule");
    if (!id) return;
    if (auto ok = service.db().DeleteSchedule(*id); !ok) return SendError(res, 404, ok.error().message);
    Reply(res, 200, {{"deleted", *id}});
  });
}

}  // namespace phenorig::daemon
