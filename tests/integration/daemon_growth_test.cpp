// GET /api/growth and `phenorig growth --plant` against phenorigd holding a season of weekly
// scans: the stored traits and the registry's sowing dates make the same curve the CLI fits from
// a table, with the fixed keys; bad requests get a 4xx with one message.
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <SQLiteCpp/SQLiteCpp.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "child_process.hpp"
#include "daemon_harness.hpp"
#include "store/database.hpp"

namespace phenorig {
namespace {
using nlohmann::json;
using namespace daemon_harness;

// Ten weekly scans of P1 (sown 2026-05-01) whose canopy volume follows K 12 L, r 0.12 / day,
// x0 40 days after sowing, stored as the daemon's jobs would store them.
void Season(const std::string& data) {
  std::filesystem::create_directories(data);
  auto db = store::Database::Open(data + "/database.sqlite");
  ASSERT_TRUE(db) << db.error().message;
  ASSERT_TRUE((*db)->AddPlant({"P1", "", "W82", "", "", "2026-05-01", "V1", ""}));
  SQLite::Database raw(data + "/database.sqlite", SQLite::OPEN_READWRITE);
  for (int week = 1; week <= 10; ++week) {
    auto scan = (*db)->CreateScan("P1", "V1", "scans/" + std::to_string(week), 36, store::ScanState::kStored);
    ASSERT_TRUE(scan);
    const double das = 7.0 * week, volume = 0.012 / (1 + std::exp(-0.12 * (das - 40)));
    // The organ step's Haun stage and its main-stem leaf of rank 1, on the thermal time the
    // climate test's log gives this scan (8 degree-days a day, and 0.25 for the two hours into
    // the scan's day at UTC+2): a phyllochron of 90 degree-days, 1 mm per degree-day of growth.
    const double gdd = 8 * das + 0.25;
    ASSERT_TRUE((*db)->StoreTraits(*scan, {}, {{"convex_hull_volume_m3", {volume, "m3"}}, {"haun_stage", {gdd / 90, "1"}}},
                                   {{3, "leaf", "rank", 1, "1"}, {3, "leaf", "length_m", 0.001 * gdd, "m"}, {3, "leaf", "stem_instance", 0, "1"},
                                    {4, "leaf", "rank", 1, "1"}, {4, "leaf", "length_m", 0.5, "m"}, {4, "leaf", "stem_instance", 1, "1"}}));
    char date[32];
    std::snprintf(date, sizeof date, "2026-%02d-%02dT00:00:00Z", das + 1 <= 31 ? 5 : das + 1 <= 61 ? 6 : 7,
                  static_cast<int>(das + 1 <= 31 ? das + 1 : das + 1 <= 61 ? das + 1 - 31 : das + 1 - 61));
    SQLite::Statement q(raw, "UPDATE scans SET created_utc = ? WHERE id = ?");
    q.bind(1, date);
    q.bind(2, static_cast<int64_t>(*scan));
    q.exec();
  }
}

TEST(DaemonGrowth, TheStoredSeasonGivesItsLaw) {
  const std::string dir = TempDir("growth");
  Season(dir + "/data");
  Daemon d(RigFile(dir, 15671), dir + "/data", 18801);
  httplib::Client c(d.url());
  auto r = c.Get("/api/growth?trait=convex_hull_volume_m3&plant=P1");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json j = json::parse(r->body);
  for (const char* key : {"model", "parameters", "inflection_x", "phases"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["points"].size(), 10u);
  EXPECT_DOUBLE_EQ(j["points"][0]["x"].get<double>(), 7) << "days after the registry's sowing date";
  EXPECT_NEAR(j["parameters"]["K"]["estimate"].get<double>(), 0.012, 1e-8);
  EXPECT_NEAR(j["inflection_x"].get<double>(), 40, 1e-4);
  EXPECT_EQ(j["phases"][1]["phase"], "accelerated");

  // The CLI asks the daemon and prints the same curve.
  int rc = 0;
  const json cli = json::parse(Cli(d, "growth --plant P1 --trait convex_hull_volume_m3 --model gompertz", &rc));
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(cli["model"], "gompertz");
  EXPECT_EQ(cli["points"], j["points"]);

  auto bad = c.Get("/api/growth?trait=convex_hull_volume_m3&plant=P1&model=spline");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  EXPECT_NE(bad->body.find("model is logistic, gompertz or richards"), std::string::npos) << bad->body;
  auto unknown = c.Get("/api/growth?trait=leaf_area_m2&plant=P1");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404) << unknown->body;
  EXPECT_NE(unknown->body.find("leaf_area_m2"), std::string::npos) << unknown->body;
}

// The climate log: a sample read from the controller's sensor through the daemon, a weather
// logger's CSV imported, a plant's thermal time since sowing from it exact to the method, and
// growth on thermal time.
TEST(DaemonGrowth, TheClimateLogGivesThermalTimeAndGrowthOnIt) {
  const std::string dir = TempDir("climate");
  Season(dir + "/data");
  testing::TurntableSim sim({"--climate-mean-c", "20", "--climate-amplitude-c", "5"});
  // The site is at UTC+2.
  const std::string rig = RigFile(dir, sim.port());
  {
    std::ifstream in(rig);
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    const size_t at = s.find("utc_offset_h = 0");
    ASSERT_NE(at, std::string::npos) << "rigs/sim.toml's [climate] moved";
    s.replace(at, 16, "utc_offset_h = 2");
    std::ofstream(rig) << s;
  }
  Daemon d(rig, dir + "/data", 18802);
  httplib::Client c(d.url());
  auto sample = c.Post("/api/temperature/sample", "", "application/json");
  ASSERT_TRUE(sample);
  ASSERT_EQ(sample->status, 201) << sample->body;
  const json s = json::parse(sample->body);
  EXPECT_EQ(s["status"], "ok");
  EXPECT_NEAR(s["temperature_c"].get<double>(), 15, 0.2) << "the sim's dawn minimum";
  EXPECT_EQ(json::parse(c.Get("/api/status")->body)["climate"]["status"], "ok");

  // A logger's season at local time UTC+2: hourly rows from sowing (2026-05-01) to 2026-07-15,
  // 12 C at night and 24 C by day as a triangle each day (12 at 00:00, 24 at 12:00 local), base
  // 10 (soybean): 2 + 14 / 2 = 8 degree-days a day by both methods, exactly.
  std::string csv = "time,temperature_c,rh\n";
  for (int day = 0; day < 76; ++day)
    for (int hour = 0; hour < 24; ++hour) {
      const int month = day < 31 ? 5 : day < 61 ? 6 : 7, dom = day < 31 ? day + 1 : day < 61 ? day - 30 : day - 60;
      char row[64];
      std::snprintf(row, sizeof row, "2026-%02d-%02dT%02d:00:00,%.3f,60\n", month, dom, hour, 12 + 12 * (hour <= 12 ? hour : 24 - hour) / 12.0);
      csv += row;
    }
  auto imported = c.Post("/api/temperature/import?name=logger.csv&utc_offset_h=2", csv, "text/csv");
  ASSERT_TRUE(imported);
  ASSERT_EQ(imported->status, 201) << imported->body;
  EXPECT_EQ(json::parse(imported->body)["from_utc"], "2026-04-30T22:00:00Z");
  // The first sample is at the site's first midnight, so from sowing to 2026-05-11 00:00 local
  // (22:00 UTC of the 10th) is ten whole days of the site.
  auto tt = c.Get("/api/thermal-time?plant=P1&to=2026-05-10T22:00:00Z");
  ASSERT_TRUE(tt);
  ASSERT_EQ(tt->status, 200) << tt->body;
  const json t = json::parse(tt->body);
  EXPECT_NEAR(t["gdd_hourly"].get<double>(), 80, 1e-9);
  EXPECT_NEAR(t["gdd_daily_mean"].get<double>(), 80, 1e-9);
  EXPECT_TRUE(t["complete"].get<bool>()) << t.dump();
  EXPECT_EQ(t["base_temperature_c"], 10);
  // A cotton plant of the same trial takes cotton's base (15.6 C) on the same log: the
  // triangle's parts above it, 8.4 hours either side of noon rising to 8.4 C above, are
  // 2 x 8.4 x 8.4 / 2 degree-hours a day (2.94 degree-days); the daily mean 18 - 15.6 = 2.4.
  auto cotton = c.Post("/api/plants", R"({"id": "C1", "sowing_date": "2026-05-01", "species": "cotton"})", "application/json");
  ASSERT_TRUE(cotton && cotton->status == 201) << (cotton ? cotton->body : "no reply");
  const json ct = json::parse(c.Get("/api/thermal-time?plant=C1&to=2026-05-10T22:00:00Z")->body);
  EXPECT_EQ(ct["base_temperature_c"], 15.6);
  EXPECT_NEAR(ct["gdd_hourly"].get<double>(), 10 * 8.4 * 8.4 / 24, 1e-9);
  EXPECT_NEAR(ct["gdd_daily_mean"].get<double>(), 10 * 2.4, 1e-9);

  // Growth on thermal time: each scan's x is its degree-days since sowing (scans at 00:00 UTC,
  // 02:00 local: 7 days and 2 hours in, the first two hours of the eighth day at 12-14 C).
  auto g = c.Get("/api/growth?trait=convex_hull_volume_m3&plant=P1&x=gdd");
  ASSERT_TRUE(g);
  ASSERT_EQ(g->status, 200) << g->body;
  const json growth = json::parse(g->body);
  ASSERT_EQ(growth["points"].size(), 10u);
  const double two_hours = (2.0 / 24) * ((12 - 10) + (14 - 10)) / 2.0;  // 12 -> 14 C over base 10
  EXPECT_NEAR(growth["points"][0]["x"].get<double>(), 7 * 8 + two_hours, 1e-9);

  // The phyllochron: the inverse slope of Haun stage on degree-days, and the main stem's leaf
  // (a tiller's leaf of the same rank, 0.5 m throughout, is not taken for it).
  auto ph = c.Get("/api/phyllochron?plant=P1");
  ASSERT_TRUE(ph);
  ASSERT_EQ(ph->status, 200) << ph->body;
  const json p = json::parse(ph->body);
  EXPECT_NEAR(p["phyllochron_cd_per_leaf"].get<double>(), 90, 1e-6);
  EXPECT_EQ(p["n"], 10);
  ASSERT_EQ(p["leaf_elongation"].size(), 9u);
  EXPECT_NEAR(p["leaf_elongation"][0]["rate_mm_per_cd"].get<double>(), 1, 1e-9);

  auto bad = c.Post("/api/temperature/import?name=bad.csv", "time,temperature_c\n2026-05-01T00:00:00,21\n2026-05-01T01:00:00,warm\n", "text/csv");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  EXPECT_NE(bad->body.find("bad.csv:3: column 'temperature_c' holds 'warm', not a number"), std::string::npos) << bad->body;
  auto unsown = c.Get("/api/thermal-time?plant=nobody");
  ASSERT_TRUE(unsown);
  EXPECT_EQ(unsown->status, 404);
}

// Repeatability through the API: six plants each scanned four times on one day (lifted and
// replaced between turns) carrying the six targets by four judges of Shrout and Fleiss (1979),
// whose ICC(2,1) is 0.29; a weekly series (P1, one scan a day) has no repeats and is left out.
TEST(DaemonGrowth, RepeatScansOfOneDayGiveEachTraitsRepeatability) {
  const std::string dir = TempDir("repeat");
  Season(dir + "/data");
  {
    auto db = store::Database::Open(dir + "/data/database.sqlite");
    ASSERT_TRUE(db);
    const double ratings[6][4] = {{9, 2, 5, 8}, {6, 1, 3, 2}, {8, 4, 6, 8}, {7, 1, 2, 6}, {10, 5, 6, 9}, {6, 2, 4, 7}};
    for (int p = 0; p < 6; ++p) {
      const std::string id = "R" + std::to_string(p);
      ASSERT_TRUE((*db)->AddPlant({id, "", "W82", "", "", "2026-05-01", "V1", ""}));
      for (int k = 0; k < 4; ++k) {
        auto scan = (*db)->CreateScan(id, "V1", "scans/" + id + std::to_string(k), 36, store::ScanState::kStored);
        ASSERT_TRUE(scan);
        ASSERT_TRUE((*db)->StoreTraits(*scan, {}, {{"leaf_count", {ratings[p][k], "1"}}}));
      }
    }
  }
  Daemon d(RigFile(dir, 15672), dir + "/data", 18803);
  int rc = 0;
  const json r = json::parse(Cli(d, "repeatability --trait leaf_count", &rc));
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(r["leaf_count"]["plants"], 6) << r.dump();
  EXPECT_EQ(r["leaf_count"]["repeats"], 4);
  EXPECT_NEAR(r["leaf_count"]["icc"].get<double>(), 0.29, 0.005);
  EXPECT_NEAR(r["leaf_count"]["ci_low"].get<double>(), 0.02, 0.01);

  // A model on the stored traits with a table sent beside them (joined on the scan here; yields
  // per plant join on the plant): scaled = 3 leaf_count + 1 exactly on the 24 repeat scans; P1's
  // ten scans have no value and are left out, with a note.
  httplib::Client c(d.url());
  auto fit = c.Post("/api/models/fit?x=leaf_count&y=leaf_count_twice&form=linear", "plant,leaf_count_twice\nR0,1\n", "text/csv");
  ASSERT_TRUE(fit);
  EXPECT_EQ(fit->status, 422) << "one plant's value is too few rows: " << fit->body;
  std::string per_scan = "scan,scaled\n";
  auto scans = c.Get("/api/traits?format=json");
  ASSERT_TRUE(scans);
  for (const auto& row : json::parse(scans->body))
    if (row["trait"] == "leaf_count") per_scan += std::to_string(row["scan"].get<int>()) + "," + std::to_string(3 * row["value"].get<double>() + 1) + "\n";
  auto stepwise = c.Post("/api/models/stepwise?response=scaled&predictors=leaf_count", per_scan, "text/csv");
  ASSERT_TRUE(stepwise);
  ASSERT_EQ(stepwise->status, 200) << stepwise->body;
  const json m = json::parse(stepwise->body);
  EXPECT_EQ(m["n"], 24);
  EXPECT_EQ(m["selected"], json::array({"leaf_count"}));
  EXPECT_NEAR(m["coefficients"]["leaf_count"]["estimate"].get<double>(), 3, 1e-5);
  EXPECT_NE(m["notes"].dump().find("10 row(s) with a missing value left out"), std::string::npos) << m["notes"];
}

// Drift: six stored scans whose reconstructions found the reference 1 % off, then 5 % off from
// the third on (a reference object swapped for a smaller one): the last five read 5 %, beyond the
// 2 % bound, so the status and GET /api/drift warn; the first scans alone do not.
TEST(DaemonGrowth, AReferenceDriftingOffItsScaleIsWarnedOf) {
  const std::string dir = TempDir("drift");
  const std::string data = dir + "/data";
  std::filesystem::create_directories(data);
  {
    auto db = store::Database::Open(data + "/database.sqlite");
    ASSERT_TRUE(db);
    ASSERT_TRUE((*db)->AddPlant({"D1", "", "W82", "", "", "2026-05-01", "V1", ""}));
    for (int k = 0; k < 6; ++k) {
      const std::string folder = "scans/d" + std::to_string(k);
      std::filesystem::create_directories(data + "/" + folder + "/recon");
      std::ofstream(data + "/" + folder + "/recon/recon.json")
          << "{\"scale\": {\"disagreement\": " << (k < 2 ? 0.01 : 0.05) << "}, \"colmap\": {\"mean_reprojection_error_px\": 0.4}}";
      ASSERT_TRUE((*db)->CreateScan("D1", "V1", folder, 36, store::ScanState::kStored));
    }
  }
  Daemon d(RigFile(dir, 15673), data, 18804);
  httplib::Client c(d.url());
  const json drift = json::parse(c.Get("/api/drift")->body);
  ASSERT_EQ(drift["scans"].size(), 6u);
  EXPECT_DOUBLE_EQ(drift["scans"][5]["reference_disagreement"].get<double>(), 0.05);
  ASSERT_EQ(drift["warnings"].size(), 1u) << drift.dump();
  EXPECT_NE(drift["warnings"][0].get<std::string>().find("5.0 % off"), std::string::npos);
  EXPECT_EQ(json::parse(c.Get("/api/status")->body)["warnings"], drift["warnings"]);
  const json early = json::parse(c.Get("/api/drift?last=2")->body);
  EXPECT_TRUE(early["warnings"].empty()) << "two scans are too few to call drift";
}

}  // namespace
}  // namespace phenorig
