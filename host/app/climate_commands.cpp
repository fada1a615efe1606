#include "climate_commands.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <vector>

#include "daemon_client.hpp"

namespace phenorig::app {

namespace {

struct ClimateArgs {
  std::string url, from, to, format = "json", file, plant, trait;
  std::vector<std::string> plants;
  double utc_offset_h = 0;
};

int Print(const char* command, const DaemonReply& r, bool csv) {
  if (!r.error.empty()) {
    std::cerr << "phenorig " << command << ": " << r.error << "\n";
    return 1;
  }
  if (csv) std::cout << r.body;
  else std::cout << nlohmann::json::parse(r.body).dump(2) << "\n";
  return 0;
}

int Log(const ClimateArgs& a) {
  std::string q = "/api/temperature?format=" + a.format;
  if (!a.from.empty()) q += "&from=" + QueryValue(a.from);
  if (!a.to.empty()) q += "&to=" + QueryValue(a.to);
  return Print("temperature", CallDaemon(a.url, "GET", q), a.format == "csv");
}

int Import(const ClimateArgs& a) {
  std::ifstream in(a.file, std::ios::binary);
  if (!in) {
    std::cerr << "phenorig temperature import: " << a.file << ": cannot be read\n";
    return 1;
  }
  std::stringstream body;
  body << in.rdbuf();
  std::ostringstream q;
  q << "/api/temperature/import?name=" << QueryValue(a.file) << "&utc_offset_h=" << a.utc_offset_h;
  return Print("temperature import", CallDaemon(a.url, "POST", q.str(), body.str(), "text/csv"), false);
}

int Phyllochron(const ClimateArgs& a) {
  return Print("phyllochron", CallDaemon(a.url, "GET", "/api/phyllochron?plant=" + QueryValue(a.plant)), false);
}

int RepeatabilityOf(const ClimateArgs& a) {
  std::string plants;
  for (const std::string& p : a.plants) plants += (plants.empty() ? "" : ",") + p;
  return Print("repeatability", CallDaemon(a.url, "GET", "/api/repeatability?trait=" + QueryValue(a.trait) + "&plants=" + QueryValue(plants)), false);
}

int ThermalTime(const ClimateArgs& a) {
  std::string q = "/api/thermal-time?plant=" + QueryValue(a.plant);
  if (!a.to.empty()) q += "&to=" + QueryValue(a.to);
  return Print("thermal-time", CallDaemon(a.url, "GET", q), false);
}

}  // namespace

void AddClimateCommands(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<ClimateArgs>();
  CLI::App* t = app.add_subcommand("temperature", "The climate log: the controller's air sensor (sampled by phenorigd) and "
                                                  "imported weather loggers");
  t->add_option("--from", a->from, "From this UTC time (ISO 8601)");
  t->add_option("--to", a->to, "Before this UTC time");
  t->add_option("--format", a->format, "json or csv")->check(CLI::IsMember({"json", "csv"}))->capture_default_str();
  t->add_option("--url", a->url, "phenorigd's address (default: PHENORIG_URL or http://127.0.0.1:8750)");
  CLI::App* imp = t->add_subcommand("import", "Add a weather logger's CSV (time and temperature columns; humidity optional)");
  imp->add_option("file", a->file, "The logger's CSV")->required();
  imp->add_option("--utc-offset-h", a->utc_offset_h, "Its times are local, this many hours ahead of UTC")->capture_default_str();
  imp->callback([a, exit_code] { *exit_code = Import(*a); });
  CLI::App* now = t->add_subcommand("sample", "Read the controller's air sensor now and store the sample");
  now->callback([a, exit_code] { *exit_code = Print("temperature sample", CallDaemon(a->url, "POST", "/api/temperature/sample"), false); });
  t->callback([t, a, exit_code] {
    if (t->get_subcommands().empty()) *exit_code = Log(*a);
  });

  CLI::App* tt = app.add_subcommand("thermal-time", "A plant's growing degree days since sowing, by the daily mean method and by "
                                                    "integration of the log above the species' base temperature, with the log's gaps");
  tt->add_option("--plant", a->plant, "The plant's id")->required();
  tt->add_option("--to", a->to, "Up to this UTC time (default: now)");
  tt->add_option("--url", a->url, "phenorigd's address (default: PHENORIG_URL or http://127.0.0.1:8750)");
  tt->callback([a, exit_code] { *exit_code = ThermalTime(*a); });

  CLI::App* ph = app.add_subcommand("phyllochron", "A plant's phyllochron (degree-days per leaf: the inverse slope of its Haun "
                                                   "stage on thermal time, with its standard error) and each main-stem leaf's "
                                                   "elongation rate between scans (mm per degree-day)");
  ph->add_option("--plant", a->plant, "The plant's id")->required();
  ph->add_option("--url", a->url, "phenorigd's address (default: PHENORIG_URL or http://127.0.0.1:8750)");
  ph->callback([a, exit_code] { *exit_code = Phyllochron(*a); });

  CLI::App* rp = app.add_subcommand("repeatability", "Each trait's repeatability from plants scanned several times on one day "
                                                     "(lifted and replaced between turns): ICC (two-way random, absolute "
                                                     "agreement) with its 95 % interval, CV, SEM and the smallest detectable change");
  rp->add_option("--trait", a->trait, "One trait (default: every trait)");
  rp->add_option("--plants", a->plants, "These plants only, comma separated")->delimiter(',');
  rp->add_option("--url", a->url, "phenorigd's address (default: PHENORIG_URL or http://127.0.0.1:8750)");
  rp->callback([a, exit_code] { *exit_code = RepeatabilityOf(*a); });
}

}  // namespace phenorig::app
