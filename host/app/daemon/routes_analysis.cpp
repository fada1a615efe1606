// Across scans: a trait's growth curve per plant or genotype (GET /api/growth), from the stored
// traits and the registry's sowing dates, computed as `phenorig growth --data` computes it; the
// climate log (GET /api/temperature, an import, a sample now) and each plant's thermal time since
// sowing (GET /api/thermal-time).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>

#include "analysis/calendar.hpp"
#include "util/clock.hpp"
#include "analysis/climate_log.hpp"
#include "analysis/growth_report.hpp"
#include "analysis/model_report.hpp"
#include "analysis/phyllochron.hpp"
#include "analysis/repeatability.hpp"
#include "analysis/thermal_time.hpp"
#include "drift.hpp"
#include "http_routes.hpp"
#include "http_util.hpp"

namespace phenorig::daemon {
using namespace http;

namespace {

// The log's temperatures as samples for thermal time, oldest first.
Result<std::vector<analysis::TemperatureSample>> TemperatureLog(RigService& service) {
  auto log = service.db().QueryClimate("", "");
  if (!log) return tl::unexpected(log.error());
  std::vector<analysis::TemperatureSample> out;
  for (const auto& c : *log)
    if (c.temperature_c)
      if (const auto day = analysis::DaysSinceEpoch(c.time_utc)) out.push_back({*day, *c.temperature_c});
  return out;
}

// The rig's thermal-time settings for this log. A gap is three missed samples at the log's own
// pace (the controller's 5 minutes, a logger's hour), or half an hour, whichever is longer; the
// pace is the log's median interval, found once per log, not once per scan.
analysis::ThermalOptions ThermalOptionsFor(RigService& service, const std::vector<analysis::TemperatureSample>& log) {
  const auto& rig = service.options().rig;
  analysis::ThermalOptions o;
  o.base_c = rig.plant.BaseTemperatureC();
  o.utc_offset_h = rig.climate.utc_offset_h;
  std::vector<double> steps;
  for (size_t i = 1; i < log.size(); ++i) steps.push_back(log[i].day - log[i - 1].day);
  double pace_s = rig.climate.sample_interval_s;
  if (!steps.empty()) {
    std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
    pace_s = steps[steps.size() / 2] * 86400;
  }
  o.max_gap_s = std::max(1800.0, 3.5 * pace_s);
  return o;
}

// Where a plant's thermal time starts: the site's midnight of its sowing date.
double SownAt(const analysis::ThermalOptions& o, double sown_day) { return sown_day - o.utc_offset_h / 24; }

// A plant's thermal time from its sowing to `to_day`.
analysis::ThermalTime SinceSowing(const std::vector<analysis::TemperatureSample>& log, const analysis::ThermalOptions& o,
                                  double sown_day, double to_day) {
  return analysis::AccumulateThermalTime(log, SownAt(o, sown_day), to_day, o);
}

json ThermalJson(const analysis::ThermalTime& t, double base_c) {
  json gaps = json::array();
  for (const auto& g : t.gaps) gaps.push_back({{"from_utc", analysis::FormatUtc(g.from_day)}, {"to_utc", analysis::FormatUtc(g.to_day)}});
  json days = json::array();
  for (const auto& d : t.days)
    days.push_back({{"date", analysis::FormatUtc(static_cast<double>(d.day)).substr(0, 10)}, {"t_min_c", d.t_min}, {"t_max_c", d.t_max},
                    {"daily_mean_gdd", d.daily_mean_gdd}, {"hourly_gdd", d.hourly_gdd}, {"complete", d.complete}});
  return {{"base_temperature_c", base_c}, {"gdd_daily_mean", t.daily_mean_gdd}, {"gdd_hourly", t.hourly_gdd},
          {"complete", t.complete}, {"gaps", gaps}, {"days", days}};
}

// The stored traits as the long table the export writes, joined with the registry.
Result<analysis::DataTable> TraitsTable(RigService& service, const store::TraitFilter& filter) {
  auto rows = service.db().QueryTraits(filter);
  if (!rows) return tl::unexpected(rows.error());
  auto plants = service.db().ListPlants();
  if (!plants) return tl::unexpected(plants.error());
  auto log = TemperatureLog(service);
  if (!log) return tl::unexpected(log.error());
  const analysis::ThermalOptions thermal = ThermalOptionsFor(service, *log);
  // One index of the log per base temperature (the plants' species) for every scan's thermal
  // time, not a walk of the log per scan.
  std::map<double, analysis::HourlyThermalIndex> index_of_base;
  auto thermal_index = [&](double base) -> const analysis::HourlyThermalIndex& {
    auto it = index_of_base.find(base);
    if (it == index_of_base.end()) {
      analysis::ThermalOptions o = thermal;
      o.base_c = base;
      it = index_of_base.emplace(base, analysis::HourlyThermalIndex(*log, o)).first;
    }
    return it->second;
  };
  std::map<std::string, std::string> sown;
  std::map<std::string, double> base_of;
  for (const auto& p : *plants) sown[p.id] = p.sowing_date, base_of[p.id] = service.options().rig.plant.BaseTemperatureFor(p.species);
  // Each scan's thermal time since its plant's sowing (hourly method), where the log covers it
  // without a gap; else empty (a growth curve on gdd then leaves that scan out).
  auto scans = service.db().ListScans(filter.plant_id);
  if (!scans) return tl::unexpected(scans.error());
  std::map<int64_t, std::string> stage_of;
  for (const auto& sc : *scans) stage_of[sc.id] = sc.stage;
  std::vector<std::vector<std::string>> cells;
  std::map<int64_t, bool> seen;
  for (const auto& r : *rows) {
    char v[32];
    std::snprintf(v, sizeof v, "%.17g", r.value);
    const std::string& stage = stage_of[r.scan_id];
    cells.push_back({std::to_string(r.scan_id), r.plant_id, r.genotype, r.date_utc, stage, r.name, v});
    if (seen[r.scan_id]) continue;
    seen[r.scan_id] = true;
    const auto at = analysis::DaysSinceEpoch(r.date_utc);
    const auto from = analysis::DaysSinceEpoch(sown[r.plant_id]);
    std::string gdd;
    if (at && from && !log->empty()) {
      const double base = base_of.count(r.plant_id) ? base_of[r.plant_id] : thermal.base_c;
      const auto t = thermal_index(base).Between(SownAt(thermal, *from), *at);
      if (t.complete) {
        std::snprintf(v, sizeof v, "%.17g", t.gdd);
        gdd = v;
      }
    }
    cells.push_back({std::to_string(r.scan_id), r.plant_id, r.genotype, r.date_utc, stage, "gdd", gdd});
  }
  auto wide = analysis::WidenTraits(analysis::TableFromRows("the stored traits", {"scan", "plant", "genotype", "date_utc", "stage", "trait", "value"}, cells));
  if (!wide) return wide;
  std::vector<std::vector<std::string>> registry;
  for (const auto& p : *plants) registry.push_back({p.id, p.sowing_date});
  return analysis::JoinOn(*wide, analysis::TableFromRows("the plant registry", {"plant", "sowing_date"}, registry));
}

}  // namespace

void InstallAnalysisRoutes(httplib::Server& server, RigService& service) {
  // The climate log, oldest first: ?from=ISO&to=ISO&format=json|csv.
  server.Get("/api/temperature", [&](const httplib::Request& req, httplib::Response& res) {
    auto log = service.db().QueryClimate(req.get_param_value("from"), req.get_param_value("to"));
    if (!log) return SendError(res, 500, log.error().message);
    auto number = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
    if (req.get_param_value("format") == "csv") {
      std::string csv = "time_utc,temperature_c,humidity_pct,status,source\n";
      for (const auto& c : *log) {
        char t[32] = "", h[32] = "";
        if (c.temperature_c) std::snprintf(t, sizeof t, "%.2f", *c.temperature_c);
        if (c.humidity_pct) std::snprintf(h, sizeof h, "%.2f", *c.humidity_pct);
        csv += c.time_utc + "," + t + "," + h + "," + c.status + "," + c.source + "\n";
      }
      res.set_content(csv, "text/csv");
      return;
    }
    json out = json::array();
    for (const auto& c : *log)
      out.push_back({{"time_utc", c.time_utc}, {"temperature_c", number(c.temperature_c)}, {"humidity_pct", number(c.humidity_pct)},
                     {"status", c.status}, {"source", c.source}});
    Reply(res, 200, out);
  });
  // Reads the controller's air sensor now (also done every climate.sample_interval_s).
  server.Post("/api/temperature/sample", [&](const httplib::Request&, httplib::Response& res) {
    const store::ClimateSample c = service.SampleClimate();
    json out = {{"time_utc", c.time_utc}, {"status", c.status}};
    if (c.temperature_c) out["temperature_c"] = *c.temperature_c;
    if (c.humidity_pct) out["humidity_pct"] = *c.humidity_pct;
    Reply(res, 201, out);
  });
  // A weather logger's CSV as the body: ?name=FILE (for messages and the samples' source) and
  // &utc_offset_h=H when its times are local.
  server.Post("/api/temperature/import", [&](const httplib::Request& req, httplib::Response& res) {
    if (req.body.size() > store::kMaxImportBytes)
      return SendError(res, 413, "the upload is " + std::to_string(req.body.size()) + " bytes; an import takes at most " +
                                     std::to_string(store::kMaxImportBytes));
    const std::string name = req.has_param("name") ? req.get_param_value("name") : "upload";
    double offset = 0;
    if (req.has_param("utc_offset_h")) {
      try {
        offset = std::stod(req.get_param_value("utc_offset_h"));
      } catch (const std::exception&) {
        return SendError(res, 400, "utc_offset_h is a number of hours, not '" + req.get_param_value("utc_offset_h") + "'");
      }
      if (!(offset >= -14 && offset <= 14)) return SendError(res, 400, "utc_offset_h must be -14 to 14");
    }
    auto rows = analysis::ParseWeatherCsv(name, req.body, offset);
    if (!rows) return SendError(res, 400, rows.error().message);
    std::vector<store::ClimateSample> samples;
    for (const auto& r : *rows) samples.push_back({analysis::FormatUtc(r.day), r.temperature_c, r.humidity_pct, "ok", name});
    if (auto ok = service.db().AddClimateSamples(samples); !ok) return SendError(res, 500, ok.error().message);
    Reply(res, 201, {{"imported", samples.size()}, {"from_utc", samples.front().time_utc}, {"to_utc", samples.back().time_utc}});
  });
  // Models on the stored traits, joined with a per-plant table sent as the body (CSV: yields
  // weighed by hand, on the plant's id): POST /api/models/stepwise?response=yield[&stage=R4]
  // [&method=forward|backward|both][&criterion=p|aic][&enter=][&remove=][&predictors=a,b]
  // [&format=csv]; POST /api/models/fit?x=&y=[&form=][&group=][&stage=][&format=csv].
  auto model_route = [&](const char* path, bool stepwise) {
    server.Post(path, [&service, stepwise](const httplib::Request& req, httplib::Response& res) {
      auto param = [&](const char* k, const std::string& fallback) { return req.has_param(k) ? req.get_param_value(k) : fallback; };
      auto table = TraitsTable(service, {});
      if (!table) return SendError(res, 500, table.error().message);
      if (!req.body.empty()) {
        if (req.body.size() > store::kMaxImportBytes) return SendError(res, 413, "the table is too large");
        auto extra = analysis::ParseDataTable(param("name", "the uploaded table"), req.body);
        if (!extra) return SendError(res, 400, extra.error().message);
        table = analysis::JoinOn(*table, *extra);
        if (!table) return SendError(res, 400, table.error().message);
      }
      table = analysis::ForStage(*table, param("stage", ""));
      if (!table) return SendError(res, 404, table.error().message);
      Result<analysis::ModelOutput> out = Fail(ErrorCode::kInvalidArgument, "");
      try {
        if (stepwise) {
          analysis::StepwiseRequest r;
          r.response = param("response", "");
          r.method = param("method", "both");
          r.criterion = param("criterion", "p");
          r.enter = std::stod(param("enter", "0.05"));
          r.remove = std::stod(param("remove", "0.10"));
          r.stage = param("stage", "");
          for (size_t at = 0, comma; at < param("predictors", "").size(); at = comma + 1) {
            const std::string list = param("predictors", "");
            comma = std::min(list.find(',', at), list.size());
            if (comma > at) r.predictors.push_back(list.substr(at, comma - at));
          }
          if (r.response.empty()) return SendError(res, 400, "response is required (e.g. ?response=yield)");
          if (r.method != "forward" && r.method != "backward" && r.method != "both") return SendError(res, 400, "method is forward, backward or both");
          if (r.criterion != "p" && r.criterion != "aic") return SendError(res, 400, "criterion is p or aic");
          out = analysis::StepwiseReport(*table, r);
        } else {
          analysis::FitRequest r;
          r.x = param("x", "");
          r.y = param("y", "");
          r.form = param("form", "all");
          r.group = param("group", "");
          r.outlier_threshold = std::stod(param("outlier_threshold", "2"));
          if (r.x.empty() || r.y.empty()) return SendError(res, 400, "x and y are required (e.g. ?x=canopy_roughness&y=agb)");
          out = analysis::FitReport(*table, r);
        }
      } catch (const std::exception&) {
        return SendError(res, 400, "enter, remove and outlier_threshold are numbers");
      }
      if (!out) return SendError(res, 422, out.error().message);
      if (param("format", "json") == "csv") return res.set_content(out->csv, "text/csv");
      Reply(res, 200, json::parse(out->json.dump()));
    });
  };
  model_route("/api/models/stepwise", true);
  model_route("/api/models/fit", false);

  // A plant's phyllochron (Haun stage on thermal time) and its leaves' elongation rates: ?plant=ID.
  server.Get("/api/phyllochron", [&](const httplib::Request& req, httplib::Response& res) {
    const std::string id = req.get_param_value("plant");
    if (id.empty()) return SendError(res, 400, "plant is required");
    auto table = TraitsTable(service, {id, "", "", ""});
    if (!table) return SendError(res, 500, table.error().message);
    const int scan = table->Find("scan"), gdd = table->Find("gdd"), haun = table->Find("haun_stage");
    std::map<int64_t, double> gdd_of_scan;
    std::vector<double> x, y;
    json points = json::array();
    for (size_t r = 0; r < table->rows(); ++r) {
      const double g = gdd >= 0 ? table->values[gdd][r] : NAN;
      if (std::isnan(g) || scan < 0) continue;
      gdd_of_scan[std::stoll(table->cells[scan][r])] = g;
      const double h = haun >= 0 ? table->values[haun][r] : NAN;
      if (std::isnan(h)) continue;
      x.push_back(g), y.push_back(h);
      points.push_back({{"scan", std::stoll(table->cells[scan][r])}, {"gdd", g}, {"haun_stage", h}});
    }
    auto fit = analysis::FitPhyllochron(x, y);
    if (!fit) return SendError(res, 404, "plant " + id + ": " + fit.error().message + " (Haun stage comes from the organ step, "
                                                                                      "[plant] species; thermal time from the climate log)");
    // Leaves of the main stem by rank, scan by scan.
    auto organs = service.db().QueryOrgans({id, "", "", ""});
    if (!organs) return SendError(res, 500, organs.error().message);
    std::map<std::pair<int64_t, int>, std::map<std::string, double>> leaf;  // (scan, instance) -> values
    for (const auto& o : *organs)
      if (o.value.organ == "leaf") leaf[{o.scan_id, o.value.instance}][o.value.name] = o.value.value;
    std::vector<analysis::LeafObservation> seen;
    for (const auto& [key, v] : leaf) {
      const auto g = gdd_of_scan.find(key.first);
      const auto rank = v.find("rank"), length = v.find("length_m"), stem = v.find("stem_instance");
      if (g == gdd_of_scan.end() || rank == v.end() || length == v.end() || (stem != v.end() && stem->second != 0)) continue;
      seen.push_back({static_cast<int>(rank->second), g->second, length->second});
    }
    json rates = json::array();
    for (const auto& e : analysis::LeafElongation(seen))
      rates.push_back({{"rank", e.rank}, {"from_gdd", e.from_gdd}, {"to_gdd", e.to_gdd}, {"rate_mm_per_cd", e.rate_mm_per_cd}});
    Reply(res, 200, {{"plant", id}, {"n", fit->n}, {"phyllochron_cd_per_leaf", fit->phyllochron_cd},
                     {"std_error", fit->phyllochron_std_error}, {"slope_leaves_per_cd", fit->slope_leaves_per_cd},
                     {"r2", fit->r2}, {"points", points}, {"leaf_elongation", rates}});
  });
  // Each trait's repeatability from the plants scanned several times on one day: ?trait=NAME (or
  // every trait) &plants=a,b (or every plant).
  server.Get("/api/repeatability", [&](const httplib::Request& req, httplib::Response& res) {
    auto split = [](const std::string& s) {
      std::vector<std::string> out;
      for (size_t at = 0; at <= s.size() && !s.empty();) {
        const size_t comma = std::min(s.find(',', at), s.size());
        if (comma > at) out.push_back(s.substr(at, comma - at));
        at = comma + 1;
      }
      return out;
    };
    auto table = TraitsTable(service, {});
    if (!table) return SendError(res, 500, table.error().message);
    auto report = analysis::RepeatabilityReport(*table, split(req.get_param_value("trait")), split(req.get_param_value("plants")));
    if (!report) return SendError(res, 404, report.error().message);
    Reply(res, 200, json::parse(report->dump()));
  });
  // The reference object's agreement and the reprojection error scan by scan, with drift warnings:
  // ?last=N (default: every stored scan).
  server.Get("/api/drift", [&](const httplib::Request& req, httplib::Response& res) {
    size_t last = 0;
    if (req.has_param("last")) {
      try {
        last = static_cast<size_t>(std::stoul(req.get_param_value("last")));
      } catch (const std::exception&) {
        return SendError(res, 400, "last is a number of scans");
      }
    }
    Reply(res, 200, DriftReport(service, last));
  });
  // A plant's thermal time since sowing: ?plant=ID[&to=ISO] (default: now), by both methods,
  // with the log's gaps and each day's figures.
  server.Get("/api/thermal-time", [&](const httplib::Request& req, httplib::Response& res) {
    const std::string id = req.get_param_value("plant");
    if (id.empty()) return SendError(res, 400, "plant is required");
    auto plant = service.db().FindPlant(id);
    if (!plant) return SendError(res, 500, plant.error().message);
    if (!*plant) return SendError(res, 404, "no plant '" + id + "'");
    const auto sown = analysis::DaysSinceEpoch((*plant)->sowing_date);
    if (!sown) return SendError(res, 409, "plant " + id + " has no sowing date: thermal time counts from sowing");
    double to = NowSeconds() / 86400;
    if (req.has_param("to")) {
      const auto t = analysis::DaysSinceEpoch(req.get_param_value("to"));
      if (!t) return SendError(res, 400, "to is an ISO 8601 time, not '" + req.get_param_value("to") + "'");
      to = *t;
    }
    auto log = TemperatureLog(service);
    if (!log) return SendError(res, 500, log.error().message);
    analysis::ThermalOptions thermal = ThermalOptionsFor(service, *log);
    thermal.base_c = service.options().rig.plant.BaseTemperatureFor((*plant)->species);
    json out = ThermalJson(SinceSowing(*log, thermal, *sown, to), thermal.base_c);
    out["plant"] = id;
    out["sowing_date"] = (*plant)->sowing_date;
    out["to_utc"] = analysis::FormatUtc(to);
    Reply(res, 200, out);
  });

  // ?trait=NAME&plant=ID | genotype=G [&x=days|gdd] [&model=logistic|gompertz|richards]
  server.Get("/api/growth", [&](const httplib::Request& req, httplib::Response& res) {
    analysis::GrowthRequest r;
    r.trait = req.get_param_value("trait");
    r.plant = req.get_param_value("plant");
    r.genotype = req.get_param_value("genotype");
    if (req.has_param("x")) r.x = req.get_param_value("x");
    const std::string model = req.has_param("model") ? req.get_param_value("model") : "logistic";
    if (r.trait.empty()) return SendError(res, 400, "trait is required (e.g. ?trait=convex_hull_volume_m3&plant=P1)");
    if (r.plant.empty() == r.genotype.empty()) return SendError(res, 400, "name one plant or one genotype");
    if (r.x != "days" && r.x != "gdd") return SendError(res, 400, "x is days or gdd, not '" + r.x + "'");
    const auto m = analysis::GrowthModelNamed(model);
    if (!m) return SendError(res, 400, "model is logistic, gompertz or richards, not '" + model + "'");
    r.model = *m;
    auto table = TraitsTable(service, {r.plant, r.genotype, "", ""});
    if (!table) return SendError(res, 500, table.error().message);
    auto report = analysis::GrowthReport(*table, r);
    if (!report) return SendError(res, 404, report.error().message);
    Reply(res, 200, json::parse(report->dump()));
  });
}

}  // namespace phenorig::daemon
