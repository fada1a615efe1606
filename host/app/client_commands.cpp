#include "client_commands.hpp"

#include <httplib.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <set>
#include <thread>
#include <tuple>

#include "daemon_client.hpp"
#include "util/toml_reader.hpp"

namespace phenorig::app {
namespace {
using nlohmann::json;

struct ClientArgs {
  std::string url;
  std::string id, barcode, genotype, treatment, pot, sowing_date, stage, group, species, csv;
  std::string plant, format = "csv", genotype_filter, from, to, out;
  std::vector<std::string> plants, groups;
  std::string weekly, at = "09:00", once, name;
  int64_t schedule_id = 0;
  int64_t scan_id = 0;
  std::string code;
  bool wait = false, json_out = false;
  int timeout_s = 1800;
  int repeat = 1;
  std::vector<int64_t> scans;
  std::string since, options_file, backend;
};

using Reply = DaemonReply;

Reply Call(const ClientArgs& a, const std::string& method, const std::string& path, const std::string& body = "",
           const std::string& type = "application/json") {
  return CallDaemon(a.url, method, path, body, type);
}

int Report(const char* command, const std::string& message) {
  std::cerr << "phenorig " << command << ": " << message << "\n";
  return 1;
}

int PlantsAdd(const ClientArgs& a) {
  const json body = {{"id", a.id}, {"barcode", a.barcode}, {"genotype", a.genotype}, {"treatment", a.treatment},
                     {"pot", a.pot}, {"sowing_date", a.sowing_date}, {"stage", a.stage}, {"group", a.group}, {"species", a.species}};
  const Reply r = Call(a, "POST", "/api/plants", body.dump());
  if (!r.error.empty()) return Report("plants add", r.error);
  std::printf("registered %s\n", a.id.c_str());
  return 0;
}

// Only the fields given on the command line change.
int PlantsEdit(const ClientArgs& a, const CLI::App& edit) {
  json body = json::object();
  for (auto [flag, key, value] : {std::tuple{"--barcode", "barcode", &a.barcode}, {"--genotype", "genotype", &a.genotype},
                                  {"--treatment", "treatment", &a.treatment}, {"--pot", "pot", &a.pot},
                                  {"--sown", "sowing_date", &a.sowing_date}, {"--stage", "stage", &a.stage}, {"--group", "group", &a.group},
                                  {"--species", "species", &a.species}})
    if (edit.count(flag) > 0) body[key] = *value;
  if (body.empty()) return Report("plants edit", "nothing to change: give --genotype, --treatment, --pot, --sown, --stage, --group, --species or --barcode");
  const Reply r = Call(a, "PATCH", "/api/plants/" + a.id, body.dump());
  if (!r.error.empty()) return Report("plants edit", r.error);
  std::printf("updated %s\n", a.id.c_str());
  return 0;
}

int PlantsList(const ClientArgs& a) {
  const Reply r = Call(a, "GET", "/api/plants");
  if (!r.error.empty()) return Report("plants list", r.error);
  if (a.json_out) {
    std::cout << r.body;
    return 0;
  }
  const json plants = json::parse(r.body);
  std::printf("%-16s %-16s %-20s %-12s %-8s %-12s %-6s %-12s %s\n", "id", "barcode", "genotype", "treatment", "pot", "sown", "stage", "group",
              "species");
  for (const auto& p : plants)
    std::printf("%-16s %-16s %-20s %-12s %-8s %-12s %-6s %-12s %s\n", p["id"].get<std::string>().c_str(),
                p["barcode"].get<std::string>().c_str(), p["genotype"].get<std::string>().c_str(), p["treatment"].get<std::string>().c_str(),
                p["pot"].get<std::string>().c_str(), p["sowing_date"].get<std::string>().c_str(), p["stage"].get<std::string>().c_str(),
                p["group"].get<std::string>().c_str(), p.value("species", std::string()).c_str());
  return 0;
}

int PlantsImport(const ClientArgs& a) {
  std::ifstream in(a.csv);
  if (!in) return Report("plants import", a.csv + ": cannot read");
  std::stringstream s;
  s << in.rdbuf();
  const Reply r = Call(a, "POST", "/api/plants/import", s.str(), "text/csv");
  if (!r.error.empty()) return Report("plants import", a.csv + ": " + r.error);
  std::printf("imported %d plants from %s\n", json::parse(r.body)["imported"].get<int>(), a.csv.c_str());
  return 0;
}

// Queues a scan of the plant on the table; its id, or 0 after one message.
int64_t QueueScan(const ClientArgs& a) {
  json body = {{"plant", a.plant}};
  if (!a.stage.empty()) body["stage"] = a.stage;
  const Reply r = Call(a, "POST", "/api/scans", body.dump());
  if (!r.error.empty()) return Report("scan", r.error), 0;
  return json::parse(r.body)["id"].get<int64_t>();
}

// Follows a scan (its state, then its reconstruction unless `turn_only`) until it is over; the
// scan's JSON, or null after one message (a lost daemon, the timeout).
json FollowScan(const ClientArgs& a, int64_t id, bool turn_only) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(a.timeout_s);
  std::string last;
  for (;;) {
    const Reply s = Call(a, "GET", "/api/scans/" + std::to_string(id));
    if (!s.error.empty()) return Report("scan", s.error), json(nullptr);
    const json scan = json::parse(s.body);
    const std::string state = scan["state"];
    std::string job_state;
    if (scan.contains("jobs") && !scan["jobs"].empty()) job_state = scan["jobs"].back()["state"];
    const std::string now = state + (job_state.empty() || turn_only ? "" : ", reconstruction " + job_state);
    if (now != last) std::fprintf(stderr, "scan %lld: %s\n", static_cast<long long>(id), now.c_str());
    last = now;
    const bool done = state == "stored" && (turn_only || job_state == "done" || job_state == "failed");
    if (state == "failed" || state == "cancelled" || done) return scan;
    if (std::chrono::steady_clock::now() > deadline)
      return Report("scan", "still " + now + " after " + std::to_string(a.timeout_s) + " s"), json(nullptr);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
}

// The scan's outcome as the user reads it; the exit status.
int PrintScan(const ClientArgs& a, const json& scan) {
  const std::string state = scan["state"];
  const std::string job_state = scan.contains("jobs") && !scan["jobs"].empty() ? scan["jobs"].back()["state"].get<std::string>() : "";
  if (a.json_out) {
    std::cout << scan.dump(2) << "\n";
  } else {
    if (!scan["reason"].get<std::string>().empty()) std::printf("reason: %s\n", scan["reason"].get<std::string>().c_str());
    if (job_state == "failed") std::printf("reconstruction failed: %s\n", scan["jobs"].back()["error"].get<std::string>().c_str());
    for (const auto& [k, v] : scan["traits"].items()) std::printf("%-32s %.6g\n", k.c_str(), v.get<double>());
    std::printf("scan folder: %s\n", scan["folder"].get<std::string>().c_str());
  }
  // A reconstruction that does not explain its own frames is said so, whatever the format.
  if (scan.contains("quality") && scan["quality"].is_object() && scan["quality"].value("suspect", false))
    std::fprintf(stderr, "phenorig scan: suspect reconstruction: %s\n", scan["quality"].value("suspect_reason", "").c_str());
  return state == "stored" && job_state == "done" ? 0 : 1;
}

// --repeat N: N turns of the same plant, the operator lifting it off the table and putting it
// back between them (asked on the terminal), for the rig's repeatability; each turn's
// reconstruction runs as usual. Ends with the scans' ids.
int RepeatScans(const ClientArgs& a) {
  std::vector<int64_t> ids;
  for (int k = 1; k <= a.repeat; ++k) {
    const int64_t id = QueueScan(a);
    if (id == 0) return 1;
    const json scan = FollowScan(a, id, true);
    if (scan.is_null()) return 1;
    if (scan["state"] != "stored")
      return Report("scan", "repeat " + std::to_string(k) + " of " + std::to_string(a.repeat) + " (scan " + std::to_string(id) +
                                ") " + scan["state"].get<std::string>() + ": " + scan["reason"].get<std::string>());
    ids.push_back(id);
    if (k < a.repeat) {
      std::fprintf(stderr, "repeat %d of %d stored: lift the plant off the table, put it back, then press Enter\n", k, a.repeat);
      std::string line;
      std::getline(std::cin, line);
    }
  }
  std::printf("%d repeats of %s:", a.repeat, a.plant.c_str());
  for (int64_t id : ids) std::printf(" scan %lld", static_cast<long long>(id));
  std::printf("\n(phenorig repeatability --plants %s, once their traits are in)\n", a.plant.c_str());
  return 0;
}

int Cancel(const ClientArgs& a) {
  const Reply r = Call(a, "POST", "/api/scans/" + std::to_string(a.scan_id) + "/cancel", "{}");
  if (!r.error.empty()) return Report("cancel", r.error);
  std::printf("cancelling scan %lld (a running turn stops; its frames are kept)\n", static_cast<long long>(a.scan_id));
  return 0;
}

int Scan(const ClientArgs& a) {
  if (a.repeat > 1) return RepeatScans(a);
  const int64_t id = QueueScan(a);
  if (id == 0) return 1;
  if (!a.wait) {
    std::printf("scan %lld of %s queued\n", static_cast<long long>(id), a.plant.c_str());
    return 0;
  }
  const json scan = FollowScan(a, id, false);
  return scan.is_null() ? 1 : PrintScan(a, scan);
}

int ScheduleAdd(const ClientArgs& a) {
  json body = {{"name", a.name}, {"plants", a.plants}, {"groups", a.groups}};
  if (!a.weekly.empty()) body["weekly"] = a.weekly, body["at"] = a.at;
  if (!a.once.empty()) body["once"] = a.once;
  const Reply r = Call(a, "POST", "/api/schedules", body.dump());
  if (!r.error.empty()) return Report("schedule add", r.error);
  std::printf("schedule %lld added\n", static_cast<long long>(json::parse(r.body)["id"].get<int64_t>()));
  return 0;
}

int ScheduleList(const ClientArgs& a) {
  const Reply r = Call(a, "GET", "/api/schedules");
  if (!r.error.empty()) return Report("schedule list", r.error);
  for (const auto& s : json::parse(r.body)) {
    std::string plants;
    for (const auto& p : s["plants"]) plants += (plants.empty() ? "" : ",") + p.get<std::string>();
    for (const auto& g : s["groups"]) plants += (plants.empty() ? "group " : ", group ") + g.get<std::string>();
    const std::string when = s.contains("weekly") ? "every " + s["weekly"].get<std::string>() + " " + s["at"].get<std::string>()
                                                  : "once " + s["once"].get<std::string>();
    std::printf("%-4lld %-16s %-20s %s\n", static_cast<long long>(s["id"].get<int64_t>()), s["name"].get<std::string>().c_str(),
                when.c_str(), plants.c_str());
  }
  return 0;
}

int ScheduleRemove(const ClientArgs& a) {
  const Reply r = Call(a, "DELETE", "/api/schedules/" + std::to_string(a.schedule_id));
  if (!r.error.empty()) return Report("schedule rm", r.error);
  std::printf("schedule %lld removed\n", static_cast<long long>(a.schedule_id));
  return 0;
}

int Placed(const ClientArgs& a) {
  const Reply r = Call(a, "POST", "/api/barcode", json{{"code", a.code}}.dump());
  if (!r.error.empty()) return Report("placed", r.error);
  std::printf("scan %lld queued\n", static_cast<long long>(json::parse(r.body)["id"].get<int64_t>()));
  return 0;
}

int Status(const ClientArgs& a) {
  const Reply r = Call(a, "GET", "/api/status");
  if (!r.error.empty()) return Report("status", r.error);
  std::cout << json::parse(r.body).dump(2) << "\n";
  return 0;
}

// `what`: traits or organs, the route and the command's name alike.
int Export(const ClientArgs& a, const std::string& what) {
  std::string query = "/api/" + what + "?format=" + a.format;
  for (const auto& [k, v] : {std::pair{"plant", a.plant}, {"genotype", a.genotype_filter}, {"from", a.from}, {"to", a.to}})
    if (!v.empty()) query += std::string("&") + k + "=" + httplib::detail::encode_query_param(v);
  const Reply r = Call(a, "GET", query);
  if (!r.error.empty()) return Report(("export " + what).c_str(), r.error);
  if (a.out.empty()) {
    std::cout << r.body;
    return 0;
  }
  std::ofstream out(a.out);
  out << r.body;
  if (!out) return Report(("export " + what).c_str(), a.out + ": cannot write");
  return 0;
}

// One line per job: where it runs, its id there, its state and the backend's last word.
int Jobs(const ClientArgs& a) {
  const Reply r = Call(a, "GET", "/api/jobs");
  if (!r.error.empty()) return Report("jobs", r.error);
  const json jobs = json::parse(r.body);
  if (a.json_out) return std::cout << jobs.dump(2) << "\n", 0;
  std::printf("%-6s %-6s %-8s %-8s %-7s %-10s %s\n", "job", "scan", "state", "backend", "id", "attempts", "reason");
  for (const auto& j : jobs) {
    const std::string why = !j.value("error", "").empty() ? j.value("error", "") : j.value("reason", "");
    std::printf("%-6lld %-6lld %-8s %-8s %-7s %-10d %s\n", static_cast<long long>(j.value("id", 0LL)),
                static_cast<long long>(j.value("scan", 0LL)), j.value("state", "").c_str(), j.value("backend", "").c_str(),
                j.value("backend_id", "").c_str(), j.value("attempts", 0), why.c_str());
  }
  return 0;
}

// Queues the re-runs, then (with --wait) follows them to the end: "12/20 done, 1 failed".
int Reprocess(const ClientArgs& a) {
  json body = {{"since", a.since}, {"plants", a.plants}, {"genotype", a.genotype_filter}, {"backend", a.backend}};
  if (!a.scans.empty()) body["scans"] = a.scans;
  if (!a.options_file.empty()) {
    try {
      json options = json::parse(TomlDocument(a.options_file).JsonText());
      if (options.contains("resources")) body["resources"] = options["resources"], options.erase("resources");
      body["options"] = options;
    } catch (const ConfigError& e) {
      return Report("reprocess", e.what());
    }
  }
  const Reply r = Call(a, "POST", "/api/reprocess", body.dump());
  if (!r.error.empty()) return Report("reprocess", r.error);
  const json queued = json::parse(r.body);
  std::set<int64_t> ids;
  for (const auto& q : queued["jobs"]) ids.insert(q["job"].get<int64_t>());
  std::printf("queued %zu re-runs on %s (jobs %lld to %lld)\n", ids.size(), queued.value("backend", "").c_str(),
              static_cast<long long>(*ids.begin()), static_cast<long long>(*ids.rbegin()));
  if (!a.wait) return 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(a.timeout_s);
  std::string last;
  for (;;) {
    const Reply j = Call(a, "GET", "/api/jobs");
    if (!j.error.empty()) return Report("reprocess", j.error);
    size_t done = 0, failed = 0;
    for (const auto& job : json::parse(j.body))
      if (ids.count(job.value("id", 0LL))) done += job["state"] == "done", failed += job["state"] == "failed";
    const std::string line = std::to_string(done + failed) + "/" + std::to_string(ids.size()) + " finished, " +
                             std::to_string(failed) + " failed";
    if (line != last) std::printf("%s\n", line.c_str()), std::fflush(stdout), last = line;
    if (done + failed == ids.size()) return failed == 0 ? 0 : 1;
    if (std::chrono::steady_clock::now() > deadline) return Report("reprocess", "still running after --timeout; `phenorig jobs` follows them");
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }
}

}  // namespace

void AddClientCommands(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<ClientArgs>();
  auto url = [&](CLI::App* c) {
    c->add_option("--url", a->url, "phenorigd's address (default: PHENORIG_URL, else http://127.0.0.1:8750)");
  };
  CLI::App* plants = app.add_subcommand("plants", "The plant registry (through phenorigd)");
  plants->require_subcommand(1);
  // The registry's fields, as add takes them and edit changes them.
  auto plant_fields = [&](CLI::App* c) {
    c->add_option("--barcode", a->barcode, "What the barcode reader sends (default: the id)");
    c->add_option("--genotype", a->genotype, "Genotype or variety");
    c->add_option("--treatment", a->treatment, "Treatment");
    c->add_option("--pot", a->pot, "Pot or position");
    c->add_option("--sown", a->sowing_date, "Sowing date, YYYY-MM-DD");
    c->add_option("--stage", a->stage, "Current growth stage (V1.., R1..)");
    c->add_option("--group", a->group, "Trial group, for schedules that scan a whole group");
    c->add_option("--species", a->species,
                  "soybean, cotton, wheat, maize, sorghum or generic: its organs and thermal time's base (default: the rig file's [plant] species)");
    url(c);
  };
  CLI::App* add = plants->add_subcommand("add", "Register a plant");
  add->add_option("id", a->id, "Plant id (the label on the pot)")->required();
  plant_fields(add);
  add->callback([a, exit_code] { *exit_code = PlantsAdd(*a); });
  CLI::App* edit = plants->add_subcommand("edit", "Change a registered plant's fields (those given; its scans stay its own)");
  edit->add_option("id", a->id, "Plant id")->required();
  plant_fields(edit);
  edit->callback([a, exit_code, edit] { *exit_code = PlantsEdit(*a, *edit); });
  CLI::App* list = plants->add_subcommand("list", "List the registered plants");
  list->add_flag("--json", a->json_out, "Print JSON");
  url(list);
  list->callback([a, exit_code] { *exit_code = PlantsList(*a); });
  CLI::App* import = plants->add_subcommand("import", "Register plants from a CSV file (header: id,barcode,genotype,treatment,pot,sowing_date,stage,group,species; any order, id required)");
  import->add_option("csv", a->csv, "CSV file")->required();
  url(import);
  import->callback([a, exit_code] { *exit_code = PlantsImport(*a); });

  CLI::App* scan = app.add_subcommand("scan", "Scan the plant that is on the table now (through phenorigd)");
  scan->add_option("--plant", a->plant, "Plant id or barcode")->required();
  scan->add_option("--stage", a->stage, "Growth stage now (default: the registry's)");
  scan->add_flag("--wait", a->wait, "Wait for the scan, its reconstruction and traits, and print them");
  scan->add_flag("--json", a->json_out, "With --wait: print the scan as one JSON object (traits under \"traits\")");
  scan->add_option("--timeout-s", a->timeout_s, "With --wait: give up after this long")->capture_default_str();
  scan->add_option("--repeat", a->repeat, "Scan the plant N times, lifting it off the table and putting it back between turns "
                                          "when asked (for the rig's repeatability)")
      ->check(CLI::Range(1, 20))
      ->capture_default_str();
  url(scan);
  scan->callback([a, exit_code] { *exit_code = Scan(*a); });

  CLI::App* cancel = app.add_subcommand("cancel", "Cancel a queued scan, or stop the running one's turn (its frames are kept)");
  cancel->add_option("scan", a->scan_id, "Scan id")->required();
  url(cancel);
  cancel->callback([a, exit_code] { *exit_code = Cancel(*a); });

  CLI::App* status = app.add_subcommand("status", "phenorigd's status: rig, current scan, jobs");
  url(status);
  status->callback([a, exit_code] { *exit_code = Status(*a); });

  CLI::App* schedule = app.add_subcommand("schedule", "Scan schedules (through phenorigd)");
  schedule->require_subcommand(1);
  CLI::App* sadd = schedule->add_subcommand("add", "Add a weekly or one-off schedule for some plants");
  sadd->add_option("--plants", a->plants, "Plant ids")->delimiter(',');
  sadd->add_option("--groups", a->groups, "Plant groups: their members when each slot comes due")->delimiter(',');
  sadd->add_option("--weekly", a->weekly, "Weekday of a weekly slot: mon .. sun");
  sadd->add_option("--at", a->at, "Local time of day of the weekly slot, HH:MM")->capture_default_str();
  sadd->add_option("--once", a->once, "A one-off slot instead: YYYY-MM-DDTHH:MM, local time");
  sadd->add_option("--name", a->name, "A name to report it by");
  url(sadd);
  sadd->callback([a, exit_code] { *exit_code = ScheduleAdd(*a); });
  CLI::App* slist = schedule->add_subcommand("list", "List the schedules");
  url(slist);
  slist->callback([a, exit_code] { *exit_code = ScheduleList(*a); });
  CLI::App* srm = schedule->add_subcommand("rm", "Remove a schedule");
  srm->add_option("id", a->schedule_id, "Schedule id")->required();
  url(srm);
  srm->callback([a, exit_code] { *exit_code = ScheduleRemove(*a); });

  CLI::App* placed = app.add_subcommand("placed", "Tell phenorigd this plant is on the table (what a barcode reader sends)");
  placed->add_option("code", a->code, "Plant id or barcode")->required();
  url(placed);
  placed->callback([a, exit_code] { *exit_code = Placed(*a); });

  CLI::App* exp = app.add_subcommand("export", "Export from phenorigd's database");
  exp->require_subcommand(1);
  CLI::App* traits = exp->add_subcommand("traits", "Every stored trait, one row per scan and trait, with its uncertainty (one SD) and its source");
  traits->add_option("--format", a->format, "csv or json")->check(CLI::IsMember({"csv", "json"}))->capture_default_str();
  traits->add_option("--plant", a->plant, "Only this plant");
  traits->add_option("--genotype", a->genotype_filter, "Only this genotype");
  traits->add_option("--from", a->from, "Scans from this UTC date or time (ISO 8601)");
  traits->add_option("--to", a->to, "... up to this one");
  traits->add_option("--out", a->out, "Write here instead of standard output");
  url(traits);
  traits->callback([a, exit_code] { *exit_code = Export(*a, "traits"); });
  CLI::App* organs = exp->add_subcommand("organs", "Every stored organ trait (leaves, stems), one row per scan, organ and trait");
  organs->add_option("--format", a->format, "csv or json")->check(CLI::IsMember({"csv", "json"}))->capture_default_str();
  organs->add_option("--plant", a->plant, "Only this plant");
  organs->add_option("--genotype", a->genotype_filter, "Only this genotype");
  organs->add_option("--from", a->from, "Scans from this UTC date or time (ISO 8601)");
  organs->add_option("--to", a->to, "... up to this one");
  organs->add_option("--out", a->out, "Write here instead of standard output");
  url(organs);
  organs->callback([a, exit_code] { *exit_code = Export(*a, "organs"); });

  CLI::App* jobs = app.add_subcommand("jobs", "phenorigd's jobs: backend (local or slurm), its id there, state and reason");
  jobs->add_flag("--json", a->json_out, "Print the jobs as JSON");
  url(jobs);
  jobs->callback([a, exit_code] { *exit_code = Jobs(*a); });

  CLI::App* rerun = app.add_subcommand(
      "reprocess", "Reconstruct and measure stored scans again (new settings, a cluster); earlier results are kept beside the new");
  rerun->add_option("--scan", a->scans, "These scans (ids; repeat or give several)");
  rerun->add_option("--since", a->since, "Scans taken on or after this UTC date or time (ISO 8601)");
  rerun->add_option("--plants", a->plants, "These plants (ids)")->delimiter(',');
  rerun->add_option("--genotype", a->genotype_filter, "Plants of this genotype");
  rerun->add_option("--options", a->options_file,
                    "A TOML file of `phenorig recon` options to change, named as the flags (voxel_mm = 1.5, "
                    "photo_consistency = false, reference_rgb = [40, 40, 230]) and, in a [resources] table, what each "
                    "job asks the cluster for (cpus, memory_mb, time_limit_min, partition, account)");
  rerun->add_option("--backend", a->backend, "Where the jobs run: local or slurm (default: the rig file's [jobs] backend)")
      ->check(CLI::IsMember({"local", "slurm"}));
  rerun->add_flag("--wait", a->wait, "Follow the jobs until all have finished");
  rerun->add_option("--timeout", a->timeout_s, "With --wait: give up following after this many seconds")->capture_default_str();
  url(rerun);
  rerun->callback([a, exit_code] { *exit_code = Reprocess(*a); });
}

}  // namespace phenorig::app
