#include "http_api.hpp"

// Eigen (through rig_service.hpp) before httplib: httplib pulls in <resolv.h>, whose `_res`
// macro would rewrite an Eigen parameter name.
#include "rig_service.hpp"
#include "sched/schedule.hpp"
#include "store/plant_fields.hpp"
#include "util/printable.hpp"

#include <httplib.h>

#include <charconv>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

namespace phenorig::daemon {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A JSON body that cannot fail: text from a client or a file that is not UTF-8 is replaced, not
// thrown over.
void Reply(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(2, ' ', false, json::error_handler_t::replace) + "\n", "application/json");
}

// Messages quote what a client sent: one printable line, however hostile the input.
void SendError(httplib::Response& res, int status, const std::string& message) {
  Reply(res, status, {{"error", Printable(message, 400)}});
}

// Bodies of JSON requests; a plant import may be larger (store::kMaxImportBytes).
constexpr size_t kMaxJsonBodyBytes = 1 << 20;

// The numeric id in a route's capture `index`, or a 400 saying it is not one.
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
    default: return 500;
  }
}

json PlantJson(const store::Plant& p) {
  return {{"id", p.id}, {"barcode", p.barcode}, {"genotype", p.genotype}, {"treatment", p.treatment},
          {"pot", p.pot}, {"sowing_date", p.sowing_date}, {"stage", p.stage}, {"group", p.group}};
}

json JobJson(const store::Job& j) {
  return {{"id", j.id},         {"kind", j.kind},           {"scan", j.scan_id},          {"state", store::JobStateName(j.state)},
          {"attempts", j.attempts}, {"error", j.error},     {"backend", j.backend},       {"backend_id", j.backend_id},
          {"reason", j.reason}};
}

json ScanJson(const store::ScanRecord& s) {
  return {{"id", s.id}, {"plant", s.plant_id}, {"stage", s.stage}, {"state", store::ScanStateName(s.state)},
          {"reason", s.reason}, {"folder", s.folder}, {"images_planned", s.images_planned},
          {"images_taken", s.images_taken}, {"created_utc", s.created_utc}, {"updated_utc", s.updated_utc},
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

// A JSON body, or a 400 naming what is wrong with it.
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

}  // namespace

void InstallRoutes(httplib::Server& server, RigService& service, const std::string& token) {
  server.set_pre_routing_handler([token](const httplib::Request& req, httplib::Response& res) {
    if (token.empty()) return httplib::Server::HandlerResponse::Unhandled;
    if (req.get_header_value("Authorization") == "Bearer " + token) return httplib::Server::HandlerResponse::Unhandled;
    SendError(res, 401, "this phenorigd needs \"Authorization: Bearer <token>\" (phenorig reads PHENORIG_TOKEN)");
    return httplib::Server::HandlerResponse::Handled;
  });

  server.Get("/api/status", [&](const httplib::Request&, httplib::Response& res) { Reply(res, 200, service.Status()); });

  server.Get("/api/plants", [&](const httplib::Request&, httplib::Response& res) {
    auto plants = service.db().ListPlants();
    if (!plants) return SendError(res, 500, plants.error().message);
    json out = json::array();
    for (const auto& p : *plants) out.push_back(PlantJson(p));
    Reply(res, 200, out);
  });
  server.Post("/api/plants", [&](const httplib::Request& req, httplib::Response& res) {
    auto body = Body(req, res);
    if (!body) return;
    store::Plant p;
    try {
      p = {Field(*body, "id"), Field(*body, "barcode"), Field(*body, "genotype"), Field(*body, "treatment"),
           Field(*body, "pot"), Field(*body, "sowing_date"), Field(*body, "stage"), Field(*body, "group")};
    } catch (const json::exception& e) {
      return SendError(res, 400, e.what());
    }
    if (auto ok = service.db().AddPlant(p); !ok) return SendError(res, StatusFor(ok.error()), ok.error().message);
    Reply(res, 201, PlantJson(p));
  });
  server.Post("/api/plants/import", [&](const httplib::Request& req, httplib::Response& res) {
    if (req.body.size() > store::kMaxImportBytes)
      return SendError(res, 413, "the upload is " + std::to_string(req.body.size()) + " bytes; an import takes at most " +
                                     std::to_string(store::kMaxImportBytes >> 20) + " MiB (split it)");
    auto plants = store::ParsePlantsCsv("upload", req.body);
    if (!plants) return SendError(res, 400, plants.error().message);
    auto n = service.db().ImportPlants(*plants, "upload");
    if (!n) return SendError(res, StatusFor(n.error()), n.error().message);
    Reply(res, 201, {{"imported", *n}});
  });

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
      json t = json::object();
      for (const auto& row : *traits)
        if (row.scan_id == id) t[row.name] = row.value;
      out["traits"] = t;
    }
    // Every measurement of the scan, latest last: which job, program and options made each.
    if (auto measured = service.db().ListMeasurements(id)) {
      json m = json::array();
      for (const auto& row : *measured) {
        json options = json::parse(row.options, nullptr, false);  // a job's specification; older rows hold a sentence
        if (options.is_discarded()) options = row.options;
        m.push_back({{"id", row.id}, {"job", row.job_id}, {"program_version", row.program_version},
                     {"created_utc", row.created_utc}, {"options", options}});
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
  server.Get(R"(/api/scans/(\d+)/frames/([^/]*))", [&](const httplib::Request& req, httplib::Response& res) {
    const auto path_id = PathId(req, res, 1, "scan");
    if (!path_id) return;
    const int64_t id = *path_id;
    const std::string name = req.matches[2];
    if (!IsSafeName(name)) return SendError(res, 400, "frame name '" + name + "' is not a file name in the scan's images/");
    auto scan = service.db().GetScan(id);
    if (!scan || !*scan || (*scan)->folder.empty()) return SendError(res, 404, "no frames for scan " + std::to_string(id));
    const fs::path file = fs::path(service.options().data_dir) / (*scan)->folder / "images" / name;
    std::ifstream in(file, std::ios::binary);
    if (!in) return SendError(res, 404, "scan " + std::to_string(id) + " has no frame " + name);
    std::stringstream data;
    data << in.rdbuf();
    res.set_content(data.str(), "image/png");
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
  // The barcode reader's message: this plant is on the table now.
  server.Post("/api/barcode", [&](const httplib::Request& req, httplib::Response& res) {
    auto body = Body(req, res);
    if (!body) return;
    std::string code;
    try {
      code = Field(*body, "code");
    } catch (const json::exception& e) {
      return SendError(res, 400, e.what());
    }
    auto id = service.PlantPlaced(code);
    if (!id) return SendError(res, StatusFor(id.error()), id.error().message);
    Reply(res, 202, {{"id", *id}, {"state", "queued"}});
  });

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
      std::string csv = std::string("scan,plant,genotype,date_utc,trait,value,unit") + (every ? ",measurement\n" : "\n");
      for (const auto& r : *rows) {
        char v[32];
        std::snprintf(v, sizeof v, "%.9g", r.value);
        csv += std::to_string(r.scan_id) + "," + r.plant_id + "," + r.genotype + "," + r.date_utc + "," + r.name + "," + v +
               "," + r.unit + (every ? "," + std::to_string(r.measurement_id) : "") + "\n";
      }
      res.set_content(csv, "text/csv");
      return;
    }
    json out = json::array();
    for (const auto& r : *rows) {
      out.push_back({{"scan", r.scan_id}, {"plant", r.plant_id}, {"genotype", r.genotype}, {"date_utc", r.date_utc},
                     {"trait", r.name}, {"value", r.value}, {"unit", r.unit}});
      if (every) out.back()["measurement"] = r.measurement_id;
    }
    Reply(res, 200, out);
  });

  // Server-Sent Events: one "data:" line per progress event, for as long as the client stays.
  server.Get("/api/events", [&](const httplib::Request&, httplib::Response& res) {
    struct Queue {
      std::mutex m;
      std::condition_variable cv;
      std::deque<std::string> events;
    };
    auto q = std::make_shared<Queue>();
    const int id = service.Subscribe([q](const json& e) {
      std::lock_guard<std::mutex> lock(q->m);
      if (q->events.size() < 1000) q->events.push_back("data: " + e.dump() + "\n\n");
      q->cv.notify_one();
    });
    res.set_chunked_content_provider(
        "text/event-stream",
        [q](size_t, httplib::DataSink& sink) {
          std::unique_lock<std::mutex> lock(q->m);
          q->cv.wait_for(lock, std::chrono::seconds(15), [&] { return !q->events.empty(); });
          if (q->events.empty()) return sink.write(": keep-alive\n\n", 14);
          while (!q->events.empty()) {
            const std::string e = std::move(q->events.front());
            q->events.pop_front();
            if (!sink.write(e.data(), e.size())) return false;
          }
          return true;
        },
        [&service, id](bool) { service.Unsubscribe(id); });
  });

  // httplib's own refusals (a body over the limit, a malformed request) and unknown routes get
  // a JSON message of the same shape as every other error.
  server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    switch (res.status) {
      case 404: return SendError(res, 404, "no such endpoint: " + req.method + " " + req.path);
      case 413: return SendError(res, 413, "the request body is larger than phenorigd takes");
      case 414: return SendError(res, 414, "the request's URI is too long");
      case 400: return SendError(res, 400, "a malformed HTTP request");
      default: return SendError(res, res.status, "HTTP status " + std::to_string(res.status));
    }
  });
  // A handler that throws is a bug of ours: say so, not "no such endpoint".
  server.set_exception_handler([](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown exception";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    SendError(res, 500, "internal error in " + req.method + " " + req.path + ": " + what);
  });
}

}  // namespace phenorig::daemon
