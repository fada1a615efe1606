// A simulated season, end to end: rig-sim's controller reports a known air temperature on a
// season clock (a day of 20 +- 5 C passes in 10.7 s), and a wheat plant on its table grows along
// a known law in the thermal time that air gives it (a leaf every 80 degree-days; a logistic
// height of 0.30 m, rate 0.01 per degree-day, inflection at 400). phenorigd keeps the same clock:
// it samples the air hourly, its weekly schedule makes a scan every Thursday noon (sowing was on
// a Friday), the operator (this test) places the plant when asked, and each scan is reconstructed
// and measured by the daemon's own job. Then its growth curve is fitted on thermal time, and its
// thermal time checked against the integral of the known air.
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "child_process.hpp"
#include "daemon_harness.hpp"
#include "sched/schedule.hpp"

namespace phenorig {
namespace {
using nlohmann::json;
using namespace daemon_harness;

constexpr double kScale = 8064;  // a week in 75 s
constexpr double kMean = 20, kAmplitude = 5, kHeightMax = 0.30, kRate = 0.01, kMid = 400;
constexpr int kWeeks = 6;

// The air's thermal time over the first `days` after sowing (base 0, never reached):
// the integral of 20 - 5 cos(2 pi t), in degree-days.
double TrueThermalTime(double days) { return kMean * days - kAmplitude / (2 * M_PI) * std::sin(2 * M_PI * days); }

double DaysAfterSowing(const std::string& utc) {
  const auto t = phenorig::sched::ParseUtcIso(utc);
  EXPECT_TRUE(t.has_value()) << utc;
  return t ? (static_cast<double>(*t) - 1777593600.0) / 86400 : 0;  // 2026-05-01T00:00:00Z
}

TEST(DaemonSeason, WeeklyScansOfAPlantGrowingAlongALawGiveBackTheLawAndTheThermalTime) {
  setenv("TZ", "UTC", 1);  // the schedule's weekly slot is in local time: the site's is UTC here
  const std::string dir = TempDir("season");
  const std::string rig = RigFile(dir, 15691);
  {
    std::ifstream in(rig);
    std::stringstream s;
    s << in.rdbuf();
    // Hourly samples: 0.45 s apart on this clock.
    std::ofstream(rig) << std::regex_replace(s.str(), std::regex(R"(sample_interval_s = 300)"), "sample_interval_s = 3600");
  }
  const double origin =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count() + 4;  // sowing, in real time
  char origin_text[32], scale_text[32];
  std::snprintf(origin_text, sizeof origin_text, "%.3f", origin);
  std::snprintf(scale_text, sizeof scale_text, "%g", kScale);
  testing::ChildProcess sim({PHENORIG_BIN_DIR "/rig-sim", "--rig", rig, "--genicam", PHENORIG_SOURCE_DIR "/rigs/sim-camera.xml",
                             "--camera-serial", "PHENORIG-SEASON", "--plant", "wheat", "--time-scale", "2", "--grow", "--base-c", "0",
                             "--phyllochron", "80", "--height-max", "0.30", "--height-rate", "0.01", "--height-mid", "400",
                             "--climate-mean-c", "20", "--climate-amplitude-c", "5", "--climate-origin-unix", origin_text,
                             "--climate-clock-scale", scale_text, "--season-truth", dir + "/season.jsonl"});
  sim.ReadLine();
  Daemon d(rig, dir + "/data", 18811,
           {"--clock-start", "2026-05-01T00:00:00Z", "--clock-scale", scale_text, "--clock-origin", origin_text,
            "--schedule-tick-s", "1800", "--missed-after-s", "86400"});
  httplib::Client c(d.url());
  const json plant = {{"id", "W1"}, {"species", "wheat"}, {"genotype", "Chinese Spring"}, {"sowing_date", "2026-05-01"}, {"stage", "V3"}};
  ASSERT_EQ(c.Post("/api/plants", plant.dump(), "application/json")->status, 201);
  auto schedule = c.Post("/api/schedules", json{{"name", "weekly"}, {"plants", {"W1"}}, {"weekly", "thu"}, {"at", "12:00"}}.dump(),
                         "application/json");
  ASSERT_EQ(schedule->status, 201) << schedule->body;

  // The operator: each waiting scan is served (the plant's barcode read) as soon as it shows,
  // the season's kWeeks of them. On a busy machine the last jobs may end after the next week's
  // slot has come: that scan waits, unserved, and is not part of the season.
  std::map<int64_t, json> stored;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(static_cast<int>(7 * 86400 * (kWeeks + 1) / kScale) + 120);
  while (stored.size() < static_cast<size_t>(kWeeks) && std::chrono::steady_clock::now() < until) {
    const json status = json::parse(c.Get("/api/status")->body);
    const json scans = json::parse(c.Get("/api/scans")->body);
    const auto served = std::count_if(scans.begin(), scans.end(), [](const json& s) { return s["state"] != "waiting"; });
    if (!status["waiting_scans"].empty() && served < kWeeks) (void)c.Post("/api/barcode", R"({"code": "W1"})", "application/json");
    for (const auto& s : scans) {
      const int64_t id = s["id"].get<int64_t>();
      if (stored.count(id) || s["state"] != "stored") continue;
      const json full = json::parse(c.Get("/api/scans/" + std::to_string(id))->body);
      if (full.contains("traits") && full["traits"].contains("plant_height_m")) stored[id] = full;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(stored.size(), static_cast<size_t>(kWeeks)) << json::parse(c.Get("/api/scans")->body).dump().substr(0, 2000);

  // What the table showed at each turn, by rig-sim's own account.
  std::vector<json> turns;
  std::ifstream season(dir + "/season.jsonl");
  for (std::string line; std::getline(season, line);) turns.push_back(json::parse(line));
  ASSERT_EQ(turns.size(), static_cast<size_t>(kWeeks)) << "one turn a week, each a plant the law could grow";
  for (const auto& t : turns) ASSERT_FALSE(t.contains("error")) << t.dump();

  // Thermal time, scan by scan, at the moment its turn began: the daemon's hourly integration of
  // its own samples against the integral of the air the controller reported. Hourly trapezoids
  // of a 24-hour sine miss a (2 pi / 24)^2 / 12 = 0.6 % share of the sine's own part, under 0.01
  // degree-days a day here; the samples' 0.01 C steps and their times' whole seconds add as little.
  size_t k = 0;
  for (const auto& [id, scan] : stored) {
    const std::string at = scan["acquired_utc"].get<std::string>();
    ASSERT_FALSE(at.empty()) << scan.dump().substr(0, 400);
    const json t = json::parse(c.Get("/api/thermal-time?plant=W1&to=" + at)->body);
    ASSERT_TRUE(t.contains("gdd_hourly")) << t.dump();
    EXPECT_NEAR(t["gdd_hourly"].get<double>(), TrueThermalTime(DaysAfterSowing(at)), 0.5) << at;
    // The turn's plant, by rig-sim's account: grown at its first frame, a second or two (some
    // 2-4 degree-days) after the turn began; its height measured as the e2e test holds it, 8 mm.
    ASSERT_LT(k, turns.size());
    const json& turn = turns[k++];
    EXPECT_NEAR(turn["thermal_time_cd"].get<double>(), t["gdd_hourly"].get<double>(), 6) << at;
    EXPECT_NEAR(scan["traits"]["plant_height_m"].get<double>(), turn["plant_height_m"].get<double>(), 0.008) << at;
    std::printf("scan %lld at %s: %.1f degree-days, height %.4f m (grown %.4f m), Haun stage %s (grown %.2f)\n",
                static_cast<long long>(id), at.c_str(), t["gdd_hourly"].get<double>(), scan["traits"]["plant_height_m"].get<double>(),
                turn["plant_height_m"].get<double>(), scan["traits"].value("haun_stage", json()).dump().c_str(),
                turn["haun_stage"].get<double>());
  }

  // The curve the heights make: the law's parameters within 5 % (seen: 0.2-0.6 % off).
  const json growth = json::parse(c.Get("/api/growth?trait=plant_height_m&plant=W1&x=gdd&model=logistic")->body);
  ASSERT_TRUE(growth.contains("parameters")) << growth.dump();
  std::printf("growth: %s\n", growth["parameters"].dump().c_str());
  EXPECT_NEAR(growth["parameters"]["K"]["estimate"].get<double>(), kHeightMax, 0.05 * kHeightMax);
  EXPECT_NEAR(growth["parameters"]["r"]["estimate"].get<double>(), kRate, 0.05 * kRate);
  EXPECT_NEAR(growth["parameters"]["x0"]["estimate"].get<double>(), kMid, 0.05 * kMid);

  // The phyllochron from the organ step's Haun stages: printed, not held to the law's 80
  // degree-days, because the organ step does not yet count a reconstructed wheat plant's leaves
  // well enough (its tillers' leaves join the main stem's).
  const json phyllochron = json::parse(c.Get("/api/phyllochron?plant=W1")->body);
  std::printf("phyllochron: %s\n", phyllochron.dump().substr(0, 400).c_str());
}

}  // namespace
}  // namespace phenorig
