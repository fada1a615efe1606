// GET /api/growth and `phenorig growth --plant` against phenorigd holding a season of weekly
// scans: the stored traits and the registry's sowing dates make the same curve the CLI fits from
// a table, with the fixed keys; bad requests get a 4xx with one message.
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <SQLiteCpp/SQLiteCpp.h>

#include <cmath>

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
    ASSERT_TRUE((*db)->StoreTraits(*scan, {}, {{"convex_hull_volume_m3", {volume, "m3"}}}));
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
  Daemon d(RigFile(dir, 15661), dir + "/data", 18791);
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

}  // namespace
}  // namespace phenorig
