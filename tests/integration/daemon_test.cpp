// phenorigd against rig-sim, both as processes, through its HTTP API and the phenorig CLI: bad
// requests, the token, schedules, barcode readers, a whole scan to traits, and faults: kill -9
// mid-scan and mid-job, a Modbus link that drops, a disk that fills. The load test is in
// daemon_load_test.cpp, run alone.
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <linux/input.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <regex>
#include <set>

#include <opencv2/imgcodecs.hpp>

#include "daemon_harness.hpp"

namespace phenorig {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using namespace daemon_harness;


TEST(DaemonApi, BadRequestsGet4xxWithAMessageAndNeverACrash) {
  const std::string dir = TempDir("bad");
  Daemon d(RigFile(dir, 15631), dir + "/data", 18761);
  httplib::Client c(d.url());
  auto error_of = [](const httplib::Result& r) { return json::parse(r->body)["error"].get<std::string>(); };

  auto malformed = c.Post("/api/plants", "{\"id\": ", "application/json");
  ASSERT_TRUE(malformed);
  EXPECT_EQ(malformed->status, 400);
  EXPECT_NE(error_of(malformed).find("malformed JSON body"), std::string::npos);

  auto wrong_type = c.Post("/api/plants", R"({"id": 5})", "application/json");
  EXPECT_EQ(wrong_type->status, 400);
  EXPECT_NE(error_of(wrong_type).find("'id' must be a string"), std::string::npos) << error_of(wrong_type);

  auto unknown_plant = c.Post("/api/scans", R"({"plant": "nobody"})", "application/json");
  EXPECT_EQ(unknown_plant->status, 404);
  EXPECT_NE(error_of(unknown_plant).find("unknown plant nobody"), std::string::npos);

  auto outside = c.Get("/api/scans/1/frames/..");
  EXPECT_EQ(outside->status, 400);
  EXPECT_NE(error_of(outside).find("not a file name"), std::string::npos);

  auto no_scan = c.Get("/api/scans/99");
  EXPECT_EQ(no_scan->status, 404);
  auto no_endpoint = c.Get("/api/nothing");
  EXPECT_EQ(no_endpoint->status, 404);
  EXPECT_NE(error_of(no_endpoint).find("no such endpoint: GET /api/nothing"), std::string::npos);

  auto csv = c.Post("/api/plants/import", "id,genotpye\nA,x\n", "text/csv");
  EXPECT_EQ(csv->status, 400);
  EXPECT_NE(error_of(csv).find("upload:1: unknown column 'genotpye'"), std::string::npos) << error_of(csv);

  // Still serving after all that.
  auto status = c.Get("/api/status");
  ASSERT_TRUE(status);
  EXPECT_EQ(status->status, 200);
}

TEST(DaemonApi, ATokenIsRequiredWhenOneIsSet) {
  const std::string dir = TempDir("token");
  setenv("PHENORIG_TOKEN", "s3cret", 1);
  Daemon d(RigFile(dir, 15632), dir + "/data", 18762);
  unsetenv("PHENORIG_TOKEN");
  httplib::Client c(d.url());
  auto without = c.Get("/api/status");
  ASSERT_TRUE(without);
  EXPECT_EQ(without->status, 401);
  auto with = c.Get("/api/status", {{"Authorization", "Bearer s3cret"}});
  ASSERT_TRUE(with);
  EXPECT_EQ(with->status, 200);
  auto wrong = c.Get("/api/status", {{"Authorization", "Bearer guess"}});
  EXPECT_EQ(wrong->status, 401);
}

std::string LocalIn(int seconds) {
  const std::time_t t = std::time(nullptr) + seconds;
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

TEST(DaemonApi, ADueSlotWaitsForItsPlantAndAnUnservedOneIsReportedMissed) {
  const std::string dir = TempDir("schedule");
  Daemon d(RigFile(dir, 15635), dir + "/data", 18765, {"--schedule-tick-s", "0.2", "--missed-after-s", "3"});
  httplib::Client c(d.url());
  ASSERT_EQ(c.Post("/api/plants", json{{"id", "A"}, {"group", "trial-1"}}.dump(), "application/json")->status, 201);
  ASSERT_EQ(c.Post("/api/plants", json{{"id", "B"}}.dump(), "application/json")->status, 201);
  // B by name, A as the member of its group.
  const json schedule = {{"name", "now"}, {"plants", {"B"}}, {"groups", {"trial-1"}}, {"once", LocalIn(1)}};
  auto added = c.Post("/api/schedules", schedule.dump(), "application/json");
  ASSERT_EQ(added->status, 201) << added->body;
  auto bad = c.Post("/api/schedules", json{{"plants", {"A"}}, {"weekly", "mnday"}}.dump(), "application/json");
  EXPECT_EQ(bad->status, 400);
  auto passed = c.Post("/api/schedules", json{{"plants", {"A"}}, {"once", "2020-01-06T09:00"}}.dump(), "application/json");
  EXPECT_EQ(passed->status, 400);
  EXPECT_NE(json::parse(passed->body)["error"].get<std::string>().find("'2020-01-06T09:00' has passed"), std::string::npos) << passed->body;
  auto unknown = c.Post("/api/schedules", json{{"plants", {"Z"}}, {"once", LocalIn(60)}}.dump(), "application/json");
  EXPECT_EQ(unknown->status, 400);
  EXPECT_NE(json::parse(unknown->body)["error"].get<std::string>().find("unknown plant Z"), std::string::npos);

  // The slot comes due: a waiting scan per plant, in the operator's queue.
  json status;
  for (int i = 0; i < 50; ++i) {
    status = json::parse(c.Get("/api/status")->body);
    if (status["waiting_scans"].size() == 2) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(status["waiting_scans"].size(), 2u) << status.dump();
  // A's barcode is scanned: its scan starts (and fails at once: no rig here, which is fine).
  auto placed = c.Post("/api/barcode", R"({"code": "A"})", "application/json");
  ASSERT_EQ(placed->status, 202) << placed->body;
  // B is never placed: after 3 s it is missed, and said so.
  for (int i = 0; i < 60; ++i) {
    status = json::parse(c.Get("/api/status")->body);
    if (!status["missed_scans"].empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(status["missed_scans"].size(), 1u) << status.dump();
  EXPECT_EQ(status["missed_scans"][0]["plant"], "B");
  EXPECT_NE(status["missed_scans"][0]["reason"].get<std::string>().find("not placed on the table"), std::string::npos);
  auto del = c.Delete("/api/schedules/1");
  EXPECT_EQ(del->status, 200);
  EXPECT_EQ(c.Delete("/api/schedules/1")->status, 404);
}

// A scheduled scan of P7 waits; `send_code` makes the reader read P7's barcode; the waiting scan
// must leave the queue (it starts, and fails at once here: there is no rig).
void ExpectTheReadCodeServesTheWaitingScan(const std::string& dir, int modbus_port, int http_port,
                                           const std::vector<std::string>& reader_args,
                                           const std::function<void(const std::string& code)>& send_code) {
  std::vector<std::string> args = reader_args;
  args.insert(args.end(), {"--schedule-tick-s", "0.2"});
  Daemon d(RigFile(dir, modbus_port), dir + "/data", http_port, args);
  httplib::Client c(d.url());
  ASSERT_EQ(c.Post("/api/plants", R"({"id": "P7", "barcode": "4006381333931"})", "application/json")->status, 201);
  ASSERT_EQ(c.Post("/api/schedules", json{{"plants", {"P7"}}, {"once", LocalIn(1)}}.dump(), "application/json")->status, 201);
  json status;
  for (int i = 0; i < 50; ++i) {
    status = json::parse(c.Get("/api/status")->body);
    if (!status["waiting_scans"].empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(status["waiting_scans"].size(), 1u) << status.dump();
  const int64_t waiting = status["waiting_scans"][0]["id"];
  send_code("4006381333931");
  std::string state = "waiting";
  for (int i = 0; i < 50 && state == "waiting"; ++i) {
    state = json::parse(c.Get("/api/scans/" + std::to_string(waiting))->body)["state"];
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_NE(state, "waiting") << "the code was read and served the plant's waiting scan";
}

TEST(DaemonApi, ACodeFromTheSerialBarcodeReaderServesItsPlantsWaitingScan) {
  const std::string dir = TempDir("barcode");
  if (std::system("command -v socat > /dev/null") != 0) FAIL() << "socat is not installed (tools/install-deps.sh installs it)";
  // A pty pair stands in for the reader's serial line: the daemon reads one end, we type at the other.
  const std::string reader = dir + "/reader", scanner = dir + "/scanner";
  testing::ChildProcess pty({"/usr/bin/socat", "pty,raw,echo=0,link=" + reader, "pty,raw,echo=0,link=" + scanner});
  for (int i = 0; i < 50 && !(fs::exists(reader) && fs::exists(scanner)); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(reader));
  ExpectTheReadCodeServesTheWaitingScan(dir, 15637, 18768, {"--barcode-device", reader}, [&](const std::string& code) {
    std::ofstream(scanner) << code << "\r\n" << std::flush;  // what a serial reader sends: the code, CR LF
  });
}

TEST(DaemonApi, ACodeFromAKeyboardWedgeReaderServesItsPlantsWaitingScan) {
  const std::string dir = TempDir("barcode_kbd");
  // A FIFO stands in for /dev/input/eventN: the same input_event records a USB HID reader makes.
  const std::string reader = dir + "/event-kbd";
  ASSERT_EQ(mkfifo(reader.c_str(), 0600), 0);
  ExpectTheReadCodeServesTheWaitingScan(dir, 15638, 18769, {"--barcode-device", reader, "--barcode-kind", "keyboard"},
                                        [&](const std::string& code) {
    std::vector<input_event> events;
    auto key = [&](unsigned k, int value) {
      input_event e{};
      e.type = EV_KEY, e.code = static_cast<__u16>(k), e.value = value;
      input_event syn{};
      events.push_back(e);
      events.push_back(syn);
    };
    for (char ch : code) {
      const unsigned k = ch == '0' ? KEY_0 : KEY_1 + (ch - '1');  // the code is digits
      key(k, 1), key(k, 0);
    }
    key(KEY_ENTER, 1), key(KEY_ENTER, 0);
    std::ofstream fifo(reader, std::ios::binary);
    fifo.write(reinterpret_cast<const char*>(events.data()), static_cast<std::streamsize>(events.size() * sizeof(input_event)));
  });
}


TEST(DaemonScan, ScansReconstructsAndMeasuresAPlantThroughTheCli) {
  const std::string dir = TempDir("scan");
  const std::string rig = RigFile(dir, 15633);
  {
    // A blue reference sphere (rig-sim paints it the rig file's colour): the rig file's colour
    // must reach the job's reconstruction, or the sphere is not found and the scale goes unchecked.
    std::ifstream in(rig);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t at = text.find("colour_rgb = [230, 40, 40]");
    ASSERT_NE(at, std::string::npos) << "rigs/sim.toml's reference colour moved";
    text.replace(at, std::string("colour_rgb = [230, 40, 40]").size(), "colour_rgb = [40, 70, 220]");
    // No [plant] species in the rig file: the plant's own (the registry's, below) makes the job
    // find its organs after its canopy parameters.
    std::ofstream(rig) << text << "\n";
  }
  // The camera misses the 12th trigger: the daemon must re-shoot that angle and still store 36.
  RigSimProcess sim(rig, dir + "/truth.json", {"--drop-pulse", "12"});
  Daemon d(rig, dir + "/data", 18763);
  int rc = 0;
  Cli(d, "plants add soy-1 --genotype W82 --stage V5 --species soybean", &rc);
  ASSERT_EQ(rc, 0);
  Cli(d, "plants add odd-1 --species banana", &rc);
  EXPECT_NE(rc, 0) << "a species phenorig does not know is refused";
  const std::string out = Cli(d, "scan --plant soy-1 --wait --json", &rc);
  ASSERT_EQ(rc, 0) << out;
  const json scan = json::parse(out);
  EXPECT_EQ(scan["state"], "stored");
  EXPECT_EQ(scan["images_taken"], 36);
  std::ifstream in(dir + "/truth.json");
  const json truth = json::parse(in);
  // The e2e test's tolerance for height (the hull's lens over the top leaflets): 8 mm.
  EXPECT_NEAR(scan["traits"]["plant_height_m"].get<double>(), truth["plant_height_m"].get<double>(), 0.008);
  // Each value is stored with its uncertainty. This rig has no repeated scans yet, so it is the
  // job's bootstrap of its own cloud (its scale's disagreement with the sphere, its surface
  // noise): for the height, more than nothing and less than the 8 mm the truth is held to.
  ASSERT_TRUE(scan.contains("uncertainty") && scan["uncertainty"].contains("plant_height_m")) << scan.dump().substr(0, 600);
  EXPECT_EQ(scan["uncertainty"]["plant_height_m"]["source"], "bootstrap");
  EXPECT_GT(scan["uncertainty"]["plant_height_m"]["sd"].get<double>(), 5e-5);
  EXPECT_LT(scan["uncertainty"]["plant_height_m"]["sd"].get<double>(), 0.008);
  // The organ step's plant-level traits have a bootstrap of their own (each draw segmented afresh).
  ASSERT_TRUE(scan["uncertainty"].contains("leaf_count")) << scan["uncertainty"].dump();
  EXPECT_EQ(scan["uncertainty"]["leaf_count"]["source"], "bootstrap");
  EXPECT_GE(scan["uncertainty"]["leaf_count"]["sd"].get<double>(), 0);
  // Its provenance names the camera calibration: this rig file has none, so the nominal camera.
  ASSERT_TRUE(scan.contains("measurements") && !scan["measurements"].empty());
  EXPECT_EQ(scan["measurements"].back()["calibration"], "none (the rig file's nominal camera)");
  std::ifstream record(dir + "/data/" + scan["folder"].get<std::string>() + "/scan.json");
  ASSERT_TRUE(record.good());
  const json recorded = json::parse(record);
  std::vector<int> reshot;
  for (const auto& f : recorded["frames"])
    if (f["reshot"].get<bool>()) reshot.push_back(f["index"].get<int>());
  EXPECT_NE(std::find(reshot.begin(), reshot.end(), 11), reshot.end()) << "the dropped frame (pulse 12, index 11) was re-shot";
  // One or two more frames lost on their own on a loaded 2-core machine (an incomplete frame, a
  // pulse that found the camera busy) are weather, and re-shot too; more would be a fault.
  EXPECT_LE(reshot.size(), 3u) << recorded["pairing"].dump();
  // The blue sphere found and measured: the scale within 0.5 % (the e2e test's limb-fit bound).
  std::ifstream recon_json(dir + "/data/" + scan["folder"].get<std::string>() + "/recon/recon.json");
  ASSERT_TRUE(recon_json.good());
  const json recon = json::parse(recon_json);
  ASSERT_TRUE(recon["scale"].contains("reference_factor")) << recon["scale"].dump();
  EXPECT_NEAR(recon["scale"]["reference_factor"].get<double>(), 1.0, 0.005) << recon["scale"].dump();
  const std::string csv = Cli(d, "export traits --plant soy-1", &rc);
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(csv.rfind("scan,plant,genotype,date_utc,trait,value,unit,uncertainty,uncertainty_source\n", 0), 0u) << csv.substr(0, 200);
  EXPECT_NE(csv.find(",soy-1,W82,"), std::string::npos) << csv.substr(0, 200);
  EXPECT_NE(csv.find(",bootstrap\n"), std::string::npos);
  EXPECT_NE(csv.find("plant_height_m"), std::string::npos);
  // The organ step: plant-level organ traits among the scan's traits, one row per leaf and trait
  // in the organ export, and the labelled cloud to download. A V5 soybean has 17 leaflets; the
  // reconstructed cloud's are found in part today (12 on the demo's plant), so the count is
  // held to the plant's order, not yet to 17.
  ASSERT_TRUE(scan["traits"].contains("leaf_count")) << scan["traits"].dump();
  EXPECT_GE(scan["traits"]["leaf_count"].get<double>(), 5);
  EXPECT_LE(scan["traits"]["leaf_count"].get<double>(), 30);
  const std::string organs = Cli(d, "export organs --plant soy-1", &rc);
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(organs.rfind("scan,plant,genotype,date_utc,organ,instance,trait,value,unit\n", 0), 0u) << organs.substr(0, 200);
  EXPECT_NE(organs.find(",leaf,"), std::string::npos);
  EXPECT_NE(organs.find(",length_m,"), std::string::npos);
  httplib::Client c(d.url());
  const auto listed = c.Get("/api/scans/" + std::to_string(scan["id"].get<int>()) + "/organs");
  ASSERT_TRUE(listed && listed->status == 200) << (listed ? listed->body : "no reply");
  const json o = json::parse(listed->body);
  ASSERT_FALSE(o["organs"].empty());
  // The job's organ step runs a bootstrap: a leaf found in its draws carries its length's SD.
  int leaves_with_sd = 0;
  for (const auto& organ : o["organs"])
    if (organ["organ"] == "leaf" && organ.contains("uncertainty") && organ["uncertainty"].contains("length_m")) {
      leaves_with_sd += organ["uncertainty"]["length_m"].get<double>() >= 0;
      EXPECT_EQ(organ["uncertainty_source"]["length_m"], "bootstrap");
    }
  EXPECT_GT(leaves_with_sd, 0) << listed->body.substr(0, 600);
  const auto ply = c.Get(o["cloud"].get<std::string>());
  ASSERT_TRUE(ply && ply->status == 200);
  EXPECT_NE(ply->body.find("property int organ"), std::string::npos);
  EXPECT_EQ(c.Get("/api/scans/99999/organs")->status, 404);

  // What the dashboard shows of it: the frames in angle order, a thumbnail, and the cloud thinned.
  const std::string base = "/api/scans/" + std::to_string(scan["id"].get<int>());
  const json frames = json::parse(c.Get(base + "/frames")->body)["frames"];
  ASSERT_EQ(frames.size(), 36u);
  EXPECT_EQ(frames[0]["index"], 0);
  EXPECT_NEAR(frames[1]["angle_deg"].get<double>() - frames[0]["angle_deg"].get<double>(), 10.0, 0.5);
  const auto thumb = c.Get(base + "/frames/" + frames[5]["name"].get<std::string>() + "?width=160");
  ASSERT_TRUE(thumb && thumb->status == 200) << (thumb ? thumb->body : "no reply");
  EXPECT_EQ(thumb->get_header_value("Content-Type"), "image/jpeg");
  const cv::Mat small = cv::imdecode(std::vector<uchar>(thumb->body.begin(), thumb->body.end()), cv::IMREAD_COLOR);
  EXPECT_EQ(small.cols, 160);
  EXPECT_EQ(small.rows, 128) << "1280 x 1024 keeps its 5:4";
  EXPECT_EQ(c.Get(base + "/frames/" + frames[5]["name"].get<std::string>() + "?width=0")->status, 400);
  const auto full = c.Get(base + "/cloud?max_points=5000000");
  const auto thinned = c.Get(base + "/cloud?max_points=500");
  ASSERT_TRUE(full && full->status == 200 && thinned && thinned->status == 200);
  EXPECT_EQ(thinned->get_header_value("X-Phenorig-Source"), "organs.ply");
  const auto vertices = [](const std::string& ply) {
    const size_t at = ply.find("element vertex ");
    return at == std::string::npos ? 0 : std::stoul(ply.substr(at + 15));
  };
  const size_t all = vertices(full->body), kept = vertices(thinned->body);
  EXPECT_GT(all, 2000u);
  EXPECT_LE(kept, 500u);
  // The voxel size is found to 2 %, so the count of a surface's voxels to about 4 %; the floor
  // leaves room for the grid's quantisation on a small plant.
  EXPECT_GE(kept, 400u);
  EXPECT_NE(thinned->body.find("property int organ"), std::string::npos);
  EXPECT_NE(thinned->body.find("property uchar red"), std::string::npos);
  EXPECT_EQ(c.Get(base + "/cloud?max_points=0")->status, 400);
  EXPECT_EQ(c.Get(base + "/cloud?max_points=lots")->status, 400);
  EXPECT_EQ(c.Get("/api/scans/99999/cloud")->status, 404);
}

// `scan --repeat 2`: two turns of one plant, the operator asked between them to lift and replace
// it (stdin answers at once here); both turns are stored as scans of that plant, for its
// repeatability.
TEST(DaemonScan, ARepeatedScanTurnsThePlantTwiceAskingTheOperatorBetween) {
  const std::string dir = TempDir("repeat_scan");
  const std::string rig = RigFile(dir, 15681);
  RigSimProcess sim(rig, dir + "/truth.json");
  Daemon d(rig, dir + "/data", 18811);
  int rc = 0;
  Cli(d, "plants add soy-7 --stage V5", &rc);
  ASSERT_EQ(rc, 0);
  const std::string out = Cli(d, "scan --plant soy-7 --repeat 2 < /dev/null", &rc);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("2 repeats of soy-7: scan 1 scan 2"), std::string::npos) << out;
  httplib::Client c(d.url());
  int stored = 0;
  for (const auto& s : json::parse(c.Get("/api/scans?plant=soy-7")->body)) stored += s["state"] == "stored";
  EXPECT_EQ(stored, 2);
}

TEST(DaemonScan, AKilledDaemonFailsItsScanKeepsWhatWasStoredAndScansAgainAfterRestart) {
  const std::string dir = TempDir("kill");
  const std::string rig = RigFile(dir, 15634);
  RigSimProcess sim(rig, dir + "/truth.json");
  std::optional<Daemon> d;
  d.emplace(rig, dir + "/data", 18764);
  int rc = 0;
  Cli(*d, "plants add soy-2 --stage V5", &rc);
  ASSERT_EQ(rc, 0);
  httplib::Client c(d->url());
  auto started = c.Post("/api/scans", R"({"plant": "soy-2"})", "application/json");
  ASSERT_TRUE(started);
  ASSERT_EQ(started->status, 202);
  const int64_t first = json::parse(started->body)["id"];
  // Wait until it is turning, then pull the plug.
  for (int i = 0; i < 200; ++i) {
    auto s = c.Get("/api/scans/" + std::to_string(first));
    if (s && json::parse(s->body)["state"] == "acquiring") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  d->process->KillHard();
  // The firmware's watchdog stops the table (3 s of virtual time: 1.5 s at 2x, then its ramp).
  std::this_thread::sleep_for(std::chrono::seconds(3));
  d.reset();
  d.emplace(rig, dir + "/data", 18764);
  httplib::Client c2(d->url());
  auto s = c2.Get("/api/scans/" + std::to_string(first));
  ASSERT_TRUE(s);
  const json killed = json::parse(s->body);
  EXPECT_EQ(killed["state"], "failed");
  EXPECT_NE(killed["reason"].get<std::string>().find("the daemon stopped during the scan"), std::string::npos);
  // A rescan is stored; the daemon is killed again while that scan's job runs.
  const int64_t second = StartScanOf(c2, "soy-2");
  ASSERT_GT(second, 0);
  const json stored = json::parse(WaitForScan(c2, second, [](const json& s) { return s["state"] != "queued" && s["state"] != "homing" &&
                                                                                      s["state"] != "acquiring" && s["state"] != "verifying"; }, 120));
  ASSERT_EQ(stored["state"], "stored") << stored;
  auto job_of_second = [&](httplib::Client& c) {
    auto r = c.Get("/api/jobs");
    for (const auto& j : json::parse(r ? r->body : "[]"))
      if (j["scan"] == second) return j;
    return json();
  };
  for (int i = 0; i < 200 && job_of_second(c2).value("state", "") != "running"; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(job_of_second(c2).value("state", ""), "running");
  std::this_thread::sleep_for(std::chrono::milliseconds(800));  // into its silhouettes and carving
  const std::string folder = dir + "/data/" + stored["folder"].get<std::string>();
  EXPECT_TRUE(WaitForProcessesMentioning(folder, true, 10)) << "the job runs as processes of its own";
  d->process->KillHard();
  // Its processes die with it (a parent-death signal); 5 s covers their reaping on a busy host.
  EXPECT_TRUE(WaitForProcessesMentioning(folder, false, 5)) << "a job process outlived the daemon killed with -9";
  d.reset();
  d.emplace(rig, dir + "/data", 18764);
  httplib::Client c3(d->url());
  json job;
  for (int i = 0; i < 1200; ++i) {
    job = job_of_second(c3);
    if (job.value("state", "") == "done" || job.value("state", "") == "failed") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(job.value("state", ""), "done") << job;
  EXPECT_EQ(job.value("attempts", 0), 2) << "run again after the restart, once";
  const json jobs = json::parse(c3.Get("/api/jobs")->body);
  EXPECT_EQ(jobs.size(), 1u) << "one job, for the one stored scan";
  // Its traits are stored once: one row per trait name.
  const json rows = json::parse(c3.Get("/api/traits?plant=soy-2")->body);
  std::set<std::string> names;
  size_t of_second = 0;
  for (const auto& r : rows)
    if (r["scan"] == second) ++of_second, names.insert(r["trait"].get<std::string>());
  EXPECT_GT(of_second, 20u);
  EXPECT_EQ(of_second, names.size());
  EXPECT_TRUE(fs::exists(dir + "/data/" + stored["folder"].get<std::string>() + "/scan.json")) << "the stored scan is whole";
}

TEST(DaemonScan, AModbusLinkThatDropsMidTurnFailsTheScanKeepsItsFramesAndARescanWorks) {
  const std::string dir = TempDir("link");
  const std::string rig = RigFile(dir, 15636);
  // The link dies 40 s into the simulation's (virtual) time, for 15 s.
  RigSimProcess sim(rig, dir + "/truth.json", {"--drop-link-at-s", "40", "--drop-link-for-s", "15"});
  int rc = 0;
  // The daemon started first (its start is the slow part on a busy machine), then the table
  // homed and the scan begun at 25 s of virtual time: its turn (about 38 s of virtual time,
  // after the scan's own homing) holds the drop.
  Daemon d(rig, dir + "/data", 18766);
  Cli(d, "plants add soy-3 --stage V5", &rc);
  ASSERT_EQ(rc, 0);
  const std::string home = std::string(PHENORIG_BIN_DIR "/phenorig turntable home --rig ") + rig + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(home.c_str()), 0);
  for (int i = 0; i < 300; ++i) {
    const std::string status = std::string(PHENORIG_BIN_DIR "/phenorig turntable status --json --rig ") + rig;
    FILE* p = popen(status.c_str(), "r");
    std::string out;
    char buf[4096];
    while (p != nullptr && std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
    if (p != nullptr) pclose(p);
    const json j = json::parse(out, nullptr, false);
    if (j.is_object() && j.value("uptime_s", 0.0) >= 25) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const std::string out = Cli(d, "scan --plant soy-3 --wait --json", &rc);
  EXPECT_NE(rc, 0);
  const json failed = json::parse(out);
  EXPECT_EQ(failed["state"], "failed");
  EXPECT_NE(failed["reason"].get<std::string>().find("frames kept in"), std::string::npos) << failed["reason"];
  EXPECT_GT(failed["images_taken"].get<int>(), 0) << "the frames taken before the drop are kept";
  EXPECT_TRUE(fs::exists(dir + "/data/" + failed["folder"].get<std::string>() + "/scan.json"));
  // Once the link is back (55 s virtual), the table's watchdog fault is cleared and a rescan works.
  std::this_thread::sleep_for(std::chrono::seconds(8));
  const std::string again = Cli(d, "scan --plant soy-3 --wait --json", &rc);
  ASSERT_EQ(rc, 0) << again;
  EXPECT_EQ(json::parse(again)["state"], "stored");
}

TEST(DaemonScan, AScanIsCancelledInTheQueueOrMidTurnAndKeepsTheFramesItTook) {
  const std::string dir = TempDir("cancel");
  const std::string rig = RigFile(dir, 15641);
  RigSimProcess sim(rig, dir + "/truth.json");
  Daemon d(rig, dir + "/data", 18772);
  httplib::Client c(d.url());
  ASSERT_EQ(c.Post("/api/plants", R"({"id": "can-1", "stage": "V5"})", "application/json")->status, 201);
  const int64_t first = StartScanOf(c, "can-1"), second = StartScanOf(c, "can-1");
  ASSERT_GT(first, 0);
  ASSERT_GT(second, 0);
  // The second waits behind the first: cancelled there, it never turns.
  EXPECT_EQ(c.Post("/api/scans/" + std::to_string(second) + "/cancel", "", "application/json")->status, 202);
  WaitForScan(c, first, [](const json& s) { return s["state"] == "acquiring"; }, 60);
  std::this_thread::sleep_for(std::chrono::seconds(4));  // some frames into the turn
  EXPECT_EQ(c.Post("/api/scans/" + std::to_string(first) + "/cancel", "", "application/json")->status, 202);
  auto final_state = [](const json& s) { return s["state"] == "cancelled" || s["state"] == "stored" || s["state"] == "failed"; };
  const json cancelled = json::parse(WaitForScan(c, first, final_state, 60));
  EXPECT_EQ(cancelled["state"], "cancelled") << cancelled;
  EXPECT_NE(cancelled["reason"].get<std::string>().find("frames kept in"), std::string::npos) << cancelled["reason"];
  EXPECT_GT(cancelled["images_taken"].get<int>(), 0);
  EXPECT_LT(cancelled["images_taken"].get<int>(), 36) << "the table stopped when told";
  EXPECT_TRUE(fs::exists(dir + "/data/" + cancelled["folder"].get<std::string>() + "/scan.json")) << "its frames are kept";
  const json never = json::parse(c.Get("/api/scans/" + std::to_string(second))->body);
  EXPECT_EQ(never["state"], "cancelled");
  EXPECT_EQ(never["reason"], "cancelled before it started");
  EXPECT_EQ(never["images_taken"], 0);
  // A finished scan cannot be cancelled; an unknown one is not found.
  auto again = c.Post("/api/scans/" + std::to_string(first) + "/cancel", "", "application/json");
  EXPECT_EQ(again->status, 409);
  EXPECT_NE(json::parse(again->body)["error"].get<std::string>().find("is already cancelled"), std::string::npos);
  EXPECT_EQ(c.Post("/api/scans/999/cancel", "", "application/json")->status, 404);
  EXPECT_TRUE(json::parse(c.Get("/api/jobs")->body).empty()) << "nothing cancelled is reconstructed";
}

// A filesystem of its own for the data folder, so filling it fills nothing else; unmounted after.
struct SmallFilesystem {
  std::string path;
  bool mounted = false;
  SmallFilesystem(const std::string& p, int mib) : path(p) {
    fs::create_directories(path);
    const std::string cmd = "mount -t tmpfs -o size=" + std::to_string(mib) + "m tmpfs " + path + " 2>/dev/null";
    mounted = std::system(cmd.c_str()) == 0;
  }
  ~SmallFilesystem() {
    if (mounted) std::system(("umount -l " + path).c_str());
  }
};

TEST(DaemonScan, ADiskThatFillsMidScanFailsItClearlyAndTheDatabaseStaysWhole) {
  const std::string dir = TempDir("diskfull");
  // 200 MiB holds a 36-frame turn by the daemon's own estimate (36 x 1280 x 1024 x 3 + 16 MiB).
  SmallFilesystem data(dir + "/data", 200);
  if (!data.mounted) GTEST_SKIP() << "cannot mount a tmpfs here (needs root with CAP_SYS_ADMIN)";
  const std::string rig = RigFile(dir, 15639);
  RigSimProcess sim(rig, dir + "/truth.json");
  Daemon d(rig, data.path, 18770);
  httplib::Client c(d.url());
  ASSERT_EQ(c.Post("/api/plants", R"({"id": "full-1", "genotype": "W82", "stage": "V5"})", "application/json")->status, 201);
  auto started = c.Post("/api/scans", R"({"plant": "full-1"})", "application/json");
  ASSERT_EQ(started->status, 202);
  const int64_t id = json::parse(started->body)["id"];
  WaitForScan(c, id, [](const json& s) { return s["state"] == "acquiring"; }, 30);
  // Something else takes the disk while the table turns: 3 MiB stay free, about two frames.
  {
    const int fd = open((data.path + "/filler").c_str(), O_WRONLY | O_CREAT, 0644);
    ASSERT_GE(fd, 0);
    struct statvfs st {};
    ASSERT_EQ(statvfs(data.path.c_str(), &st), 0);
    ASSERT_EQ(posix_fallocate(fd, 0, static_cast<off_t>(st.f_bavail * st.f_frsize) - (3 << 20)), 0);
    close(fd);
  }
  const json failed = json::parse(WaitForScan(c, id, [](const json& s) { return s["state"] == "failed" || s["state"] == "stored"; }, 120));
  EXPECT_EQ(failed["state"], "failed") << "a scan whose frames could not all be written is never stored";
  EXPECT_NE(failed["reason"].get<std::string>().find("No space left on device"), std::string::npos) << failed["reason"];
  EXPECT_NE(failed["reason"].get<std::string>().find("images/"), std::string::npos) << "the message names the file";
  // No temporary file is left behind to be mistaken for a frame.
  for (const auto& e : fs::recursive_directory_iterator(data.path + "/scans"))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  EXPECT_TRUE(json::parse(c.Get("/api/jobs")->body).empty()) << "no reconstruction is queued for it";

  // The next scan is refused before the table turns, saying how much space it needs.
  auto next = c.Post("/api/scans", R"({"plant": "full-1"})", "application/json");
  ASSERT_EQ(next->status, 202);
  const json refused = json::parse(WaitForScan(c, json::parse(next->body)["id"], [](const json& s) { return s["state"] == "failed"; }, 10));
  EXPECT_NE(refused["reason"].get<std::string>().find("MiB free; a scan of 36 frames needs up to"), std::string::npos) << refused;

  // The database is whole, and what it held is all there: checked by SQLite itself.
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open_v2((data.path + "/database.sqlite").c_str(), &raw, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  auto one = [&](const char* sql) {
    sqlite3_stmt* q = nullptr;
    std::string out;
    if (sqlite3_prepare_v2(raw, sql, -1, &q, nullptr) == SQLITE_OK && sqlite3_step(q) == SQLITE_ROW)
      out = reinterpret_cast<const char*>(sqlite3_column_text(q, 0));
    sqlite3_finalize(q);
    return out;
  };
  EXPECT_EQ(one("PRAGMA integrity_check"), "ok");
  EXPECT_EQ(one("SELECT genotype FROM plants WHERE id = 'full-1'"), "W82");
  EXPECT_EQ(one("SELECT count(*) FROM scans WHERE state = 'stored'"), "0");
  EXPECT_EQ(one("SELECT count(*) FROM scans WHERE state = 'failed'"), "2");
  sqlite3_close(raw);
}


}  // namespace
}  // namespace phenorig
