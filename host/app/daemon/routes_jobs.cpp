// The jobs: stored scans re-run (reprocess), the job list, and the traits they measured.
#include "http_routes.hpp"
#include "http_util.hpp"

namespace phenorig::daemon {
using namespace http;

void InstallJobRoutes(httplib::Server& server, RigService& service) {
  // Stored scans reconstructed and measured again, one job each: {"scans": [ids], "since":
  // "DATE", "plants": [ids], "genotype": "G", "options": {"voxel_mm": 1.5, ...}, "backend":
  // "local"|"slurm", "resources": {"time_limit_min": 30, ...}}, every part optional.
  server.Post("/api/reprocess", [&](const httplib::Request& req, httplib::Response& res) {
    auto body = Body(req, res);
    if (!body) return;
    ReprocessRequest r;
    try {
      r.since_utc = Field(*body, "since");
      r.genotype = Field(*body, "genotype");
      r.backend = Field(*body, "backend");
      if (body->contains("scans")) r.scans = body->at("scans").get<std::vector<int64_t>>();
      if (body->contains("plants")) r.plants = body->at("plants").get<std::vector<std::string>>();
      if (body->contains("options")) r.options = body->at("options");
      if (body->contains("resources")) r.resources = body->at("resources");
    } catch (const json::exception& e) {
      return SendError(res, 400, e.what());
    }
    auto queued = service.Reprocess(r);
    if (!queued) return SendError(res, StatusFor(queued.error()), queued.error().message);
    json jobs = json::array();
    for (const auto& q : *queued) jobs.push_back({{"job", q.job}, {"scan", q.scan}});
    Reply(res, 202, {{"jobs", jobs}, {"count", queued->size()}, {"backend", r.backend.empty() ? service.DefaultBackend() : r.backend}});
  });

  server.Get("/api/jobs", [&](const httplib::Request&, httplib::Response& res) {
    auto jobs = service.db().ListJobs();
    if (!jobs) return SendError(res, 500, jobs.error().message);
    json out = json::array();
    for (const auto& j : *jobs) out.push_back(JobJson(j));
    Reply(res, 200, out);
  });

  server.Get("/api/traits", [&](const httplib::Request& req, httplib::Response& res) {
    store::TraitFilter f{req.get_param_value("plant"), req.get_param_value("genotype"), req.get_param_value("from"),
                         req.get_param_value("to")};
    const bool every = req.get_param_value("measurements") == "all";  // earlier measurements too, each with its id
    f.every_measurement = every;
    auto rows = service.db().QueryTraits(f);
    if (!rows) return SendError(res, 500, rows.error().message);
    if (req.get_param_value("format") == "csv") {
      std::string csv = std::string("scan,plant,genotype,date_utc,trait,value,unit") + (every ? ",measurement" : "") +
                        ",uncertainty,uncertainty_source\n";
      for (const auto& r : *rows) {
        char v[32], u[32] = "";
        std::snprintf(v, sizeof v, "%.9g", r.value);
        if (r.uncertainty) std::snprintf(u, sizeof u, "%.6g", r.uncertainty->sd);
        csv += std::to_string(r.scan_id) + "," + r.plant_id + "," + r.genotype + "," + r.date_utc + "," + r.name + "," + v +
               "," + r.unit + (every ? "," + std::to_string(r.measurement_id) : "") + "," + u + "," +
               (r.uncertainty ? r.uncertainty->source : "") + "\n";
      }
      res.set_content(csv, "text/csv");
      return;
    }
    json out = json::array();
    for (const auto& r : *rows) {
      out.push_back({{"scan", r.scan_id}, {"plant", r.plant_id}, {"genotype", r.genotype}, {"date_utc", r.date_utc},
                     {"trait", r.name}, {"value", r.value}, {"unit", r.unit},
                     {"uncertainty", r.uncertainty ? json(r.uncertainty->sd) : json(nullptr)},
                     {"uncertainty_source", r.uncertainty ? json(r.uncertainty->source) : json(nullptr)}});
      if (every) out.back()["measurement"] = r.measurement_id;
    }
    Reply(res, 200, out);
  });
  // Organ-level traits, one row per scan, organ and trait (each scan's latest measurement).
  server.Get("/api/organs", [&](const httplib::Request& req, httplib::Response& res) {
    const store::TraitFilter f{req.get_param_value("plant"), req.get_param_value("genotype"), req.get_param_value("from"),
                               req.get_param_value("to")};
    auto rows = service.db().QueryOrgans(f);
    if (!rows) return SendError(res, 500, rows.error().message);
    if (req.get_param_value("format") == "csv") {
      std::string csv = "scan,plant,genotype,date_utc,organ,instance,trait,value,unit\n";
      for (const auto& r : *rows) {
        char v[32];
        std::snprintf(v, sizeof v, "%.9g", r.value.value);
        csv += std::to_string(r.scan_id) + "," + r.plant_id + "," + r.genotype + "," + r.date_utc + "," + r.value.organ + "," +
               std::to_string(r.value.instance) + "," + r.value.name + "," + v + "," + r.value.unit + "\n";
      }
      res.set_content(csv, "text/csv");
      return;
    }
    json out = json::array();
    for (const auto& r : *rows)
      out.push_back({{"scan", r.scan_id}, {"plant", r.plant_id}, {"genotype", r.genotype}, {"date_utc", r.date_utc},
                     {"organ", r.value.organ}, {"instance", r.value.instance}, {"trait", r.value.name}, {"value", r.value.value},
                     {"unit", r.value.unit}});
    Reply(res, 200, out);
  });
}

}  // namespace phenorig::daemon
