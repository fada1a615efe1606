// What phenorigd serves the dashboard beyond the scans' own routes, with phenorigd and rig-sim as
// processes: the rig's controller and camera, homing and clearing a fault from the API (and the
// CLI that calls it), editing a plant, and the dashboard's files beside a token-guarded API.
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "daemon_harness.hpp"

namespace phenorig {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using namespace daemon_harness;

json Body(const httplib::Result& r) { return json::parse(r->body); }

TEST(DaemonDashboard, TheRigsControllerAndCameraAreShownAndAFaultIsClearedAndTheTableHomed) {
  const std::string dir = TempDir("dashboard_rig");
  const std::string rig = RigFile(dir, 15691);
  RigSimProcess sim(rig, dir + "/truth.json");
  Daemon d(rig, dir + "/data", 18831);
  httplib::Client c(d.url());
  c.set_read_timeout(120);

  auto state = c.Get("/api/rig");
  ASSERT_TRUE(state && state->status == 200);
  json j = Body(state);
  EXPECT_EQ(j["controller"]["reachable"], true) << j.dump();
  EXPECT_EQ(j["controller"]["state"], "idle");
  EXPECT_EQ(j["controller"]["fault"], "");
  EXPECT_EQ(j["camera"]["present"], true) << j.dump();
  EXPECT_EQ(j["camera"]["serial"], "PHENORIG-DAEMON");
  EXPECT_TRUE(j["scan"].is_null());

  // An e-stop from the controller's own client latches a fault; the API names it and what to do.
  ASSERT_EQ(std::system((PHENORIG_BIN_DIR "/phenorig turntable estop --rig " + rig + " > /dev/null").c_str()), 0);
  j = Body(c.Get("/api/rig"));
  EXPECT_EQ(j["controller"]["state"], "fault") << j.dump();
  EXPECT_EQ(j["controller"]["fault"], "e-stop commanded");
  EXPECT_EQ(j["controller"]["fault_action"], "clear the fault, then home the table");
  // Homing is refused while the fault is latched: 409, with the controller's reason.
  auto refused = c.Post("/api/rig/home", "{}", "application/json");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 409) << refused->body;
  EXPECT_NE(Body(refused)["error"].get<std::string>().find("fault"), std::string::npos) << refused->body;

  int rc = 0;
  const std::string cleared = Cli(d, "rig clear-fault", &rc);
  EXPECT_EQ(rc, 0) << cleared;
  EXPECT_NE(cleared.find("controller idle"), std::string::npos) << cleared;
  auto homed = c.Post("/api/rig/home", "{}", "application/json");
  ASSERT_TRUE(homed);
  ASSERT_EQ(homed->status, 200) << homed->body;
  EXPECT_EQ(Body(homed)["controller"]["homed"], true) << homed->body;
  EXPECT_NEAR(Body(homed)["controller"]["angle_deg"].get<double>(), 0.0, 0.01);
  const std::string status = Cli(d, "rig status", &rc);
  EXPECT_EQ(rc, 0);
  EXPECT_NE(status.find("homed"), std::string::npos) << status;
  EXPECT_NE(status.find("camera"), std::string::npos) << status;
}

TEST(DaemonDashboard, AnUnreachableControllerIsSaidSoAndItsActionsGet503) {
  const std::string dir = TempDir("dashboard_norig");
  Daemon d(RigFile(dir, 15692), dir + "/data", 18832);  // nothing listens on 15692
  httplib::Client c(d.url());
  c.set_read_timeout(60);
  const json j = Body(c.Get("/api/rig"));
  EXPECT_EQ(j["controller"]["reachable"], false) << j.dump();
  EXPECT_NE(j["controller"]["error"].get<std::string>().find("15692"), std::string::npos) << j.dump();
  auto home = c.Post("/api/rig/home", "{}", "application/json");
  ASSERT_TRUE(home);
  EXPECT_EQ(home->status, 503) << home->body;
  int rc = 0;
  Cli(d, "rig home", &rc);
  EXPECT_EQ(rc, 1);
  Cli(d, "cancel 99999", &rc);
  EXPECT_EQ(rc, 1) << "no such scan";
}

TEST(DaemonDashboard, APlantIsEditedFieldByFieldAndItsIdAndOthersBarcodesStayTheirs) {
  const std::string dir = TempDir("dashboard_edit");
  Daemon d(RigFile(dir, 15693), dir + "/data", 18833);
  httplib::Client c(d.url());
  ASSERT_EQ(c.Post("/api/plants", R"({"id": "E1", "genotype": "W82", "stage": "V2", "barcode": "BC-1"})", "application/json")->status, 201);
  ASSERT_EQ(c.Post("/api/plants", R"({"id": "E2", "barcode": "BC-2"})", "application/json")->status, 201);

  auto edited = c.Patch("/api/plants/E1", R"({"stage": "V4", "group": "trial-b"})", "application/json");
  ASSERT_TRUE(edited);
  EXPECT_EQ(edited->status, 200) << edited->body;
  json plants = Body(c.Get("/api/plants"));
  ASSERT_EQ(plants.size(), 2u);
  EXPECT_EQ(plants[0]["id"], "E1");
  EXPECT_EQ(plants[0]["stage"], "V4");
  EXPECT_EQ(plants[0]["group"], "trial-b");
  EXPECT_EQ(plants[0]["genotype"], "W82") << "a field the edit did not name keeps its value";
  EXPECT_EQ(plants[0]["barcode"], "BC-1");

  EXPECT_EQ(c.Patch("/api/plants/E1", R"({"id": "E9"})", "application/json")->status, 400);
  auto taken = c.Patch("/api/plants/E1", R"({"barcode": "BC-2"})", "application/json");
  EXPECT_EQ(taken->status, 400);
  EXPECT_NE(Body(taken)["error"].get<std::string>().find("already plant E2's"), std::string::npos) << taken->body;
  auto bad_date = c.Patch("/api/plants/E1", R"({"sowing_date": "2026/11/02"})", "application/json");
  EXPECT_EQ(bad_date->status, 400);
  EXPECT_NE(Body(bad_date)["error"].get<std::string>().find("sowing_date"), std::string::npos) << bad_date->body;
  EXPECT_EQ(c.Patch("/api/plants/NOBODY", R"({"stage": "V1"})", "application/json")->status, 404);
  // Nothing of the refused edits stuck.
  plants = Body(c.Get("/api/plants"));
  EXPECT_EQ(plants[0]["barcode"], "BC-1");
  EXPECT_EQ(plants[0]["sowing_date"], "");

  int rc = 0;
  const std::string out = Cli(d, "plants edit E2 --genotype 'PI 416937' --sown 2026-11-02", &rc);
  EXPECT_EQ(rc, 0) << out;
  plants = Body(c.Get("/api/plants"));
  EXPECT_EQ(plants[1]["genotype"], "PI 416937");
  EXPECT_EQ(plants[1]["sowing_date"], "2026-11-02");
  EXPECT_EQ(plants[1]["stage"], "");
  Cli(d, "plants edit E2", &rc);
  EXPECT_EQ(rc, 1) << "an edit that changes nothing is an error";
}

TEST(DaemonDashboard, TheDashboardsFilesNeedNoTokenWhereTheApiDoes) {
  const std::string dir = TempDir("dashboard_web");
  fs::create_directories(dir + "/web/assets");
  std::ofstream(dir + "/web/index.html") << "<!doctype html><title>phenorig dashboard</title>";
  std::ofstream(dir + "/web/assets/app.js") << "console.log('phenorig');";
  setenv("PHENORIG_TOKEN", "s3cret", 1);
  Daemon d(RigFile(dir, 15694), dir + "/data", 18834, {"--web", dir + "/web"});
  unsetenv("PHENORIG_TOKEN");
  httplib::Client c(d.url());
  auto index = c.Get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  EXPECT_NE(index->body.find("phenorig dashboard"), std::string::npos);
  auto script = c.Get("/assets/app.js");
  ASSERT_TRUE(script);
  EXPECT_EQ(script->status, 200);
  EXPECT_EQ(script->get_header_value("Content-Type"), "text/javascript");
  EXPECT_EQ(c.Get("/api/status")->status, 401);
  EXPECT_EQ(c.Get("/api/status", {{"Authorization", "Bearer s3cret"}})->status, 200);
}

TEST(DaemonDashboard, WithoutABuiltDashboardTheRootSaysHowToBuildIt) {
  const std::string dir = TempDir("dashboard_noweb");
  Daemon d(RigFile(dir, 15695), dir + "/data", 18835, {"--web", dir + "/no-such-folder"});
  httplib::Client c(d.url());
  auto index = c.Get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  EXPECT_NE(index->body.find("tools/web.sh"), std::string::npos) << index->body;
  EXPECT_NE(index->body.find(dir + "/no-such-folder"), std::string::npos);
}

}  // namespace
}  // namespace phenorig
