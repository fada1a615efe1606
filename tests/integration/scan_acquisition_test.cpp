// A scan's turn on the simulated rig through the real drivers (Modbus client, Aravis over
// loopback): frames paired with the firmware's trigger log, a frame the camera missed re-shot by
// stop-and-shoot, a camera that leaves the network mid-turn ending the turn with the frames kept.
// The test pattern shows the table angle latched with each pulse, so every frame proves its angle.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <thread>

#include "acquire/scan_writer.hpp"
#include "acquire/turn_acquisition.hpp"
#include "camera/aravis/aravis_camera.hpp"
#include "plc/turntable_client.hpp"
#include "rig-sim/rig_sim.hpp"
#include "rig-sim/test_pattern.hpp"
#include "rig/rig_file.hpp"

namespace phenorig {
namespace {

struct SimScan {
  std::unique_ptr<rigsim::RigSim> rig;
  std::unique_ptr<camera::Camera> camera;
  std::unique_ptr<plc::TurntableClient> table;
};

SimScan Start(rigsim::RigSimOptions o) {
  SimScan s;
  o.turntable.server.tcp_host = "127.0.0.1";
  o.turntable.server.tcp_port = 0;
  o.turntable.time_scale = 10;  // a 50 s turn in 5 s: a pulse every 139 ms
  o.camera_serial = "PHENORIG-SCANT";
  o.genicam_xml = PHENORIG_SOURCE_DIR "/rigs/sim-camera.xml";
  auto rig = rigsim::RigSim::Start(o, rigsim::DrawTestPattern);
  EXPECT_TRUE(rig) << rig.error().message;
  if (!rig) return s;
  s.rig = std::move(*rig);
  s.rig->RunInBackground();
  auto cam = camera::OpenAravisCamera(s.rig->camera_id());
  EXPECT_TRUE(cam) << cam.error().message;
  if (!cam) return s;
  s.camera = std::move(*cam);
  EXPECT_TRUE(s.camera->SetRoi({0, 0, 320, 256}));  // small frames: see aravis_camera_test.cpp
  EXPECT_TRUE(s.camera->SetTrigger({camera::TriggerMode::kLine, "Line0", true}));
  EXPECT_TRUE(s.camera->Start());
  plc::ClientOptions co;
  co.endpoint = *plc::ParseEndpoint(s.rig->turntable_url());
  auto table = plc::TurntableClient::Connect(co);
  EXPECT_TRUE(table) << table.error().message;
  if (!table) return s;
  s.table = std::move(*table);
  EXPECT_TRUE(s.table->SetWatchdog(10000));
  EXPECT_TRUE(s.table->Home());
  EXPECT_TRUE(s.table->WaitUntilIdle(std::chrono::seconds(60), {}));
  return s;
}

double ShownAngle(const camera::Frame& f) {
  const uint8_t* p = f.rgb.data();  // test pattern header: angle in centidegrees
  return ((p[0] << 8) | p[3]) / 100.0;
}

double AngleDiff(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 360.0);
  return std::min(d, 360 - d);
}

// One turn of 36 frames, re-shooting what is missing.
Result<acquire::TurnResult> TurnOf36(SimScan& s) {
  acquire::TurnOptions t;
  t.images = 36;
  t.settle_s = 0.2;
  return acquire::AcquireTurn(*s.camera, *s.table, t);
}

// 36 frames, each logged at its planned angle and showing the table there.
void ExpectEveryFrameShowsItsAngle(const acquire::TurnResult& turn) {
  ASSERT_EQ(turn.frames.size(), 36u);
  for (size_t k = 0; k < 36; ++k) {
    const acquire::TakenFrame& f = turn.frames[k];
    EXPECT_EQ(f.index, static_cast<int>(k));
    // The plan: every 10 degrees from the rotation's start (homing left the table at 0).
    EXPECT_LT(AngleDiff(f.angle_deg, 10.0 * k), 0.05) << "frame " << k << " logged at " << f.angle_deg;
    // What the frame shows is the table where the log says: the table's lag (0.07 deg at
    // 7.2 deg/s and 10 ms) plus the 0.01 deg encoding, far inside one 10 deg trigger period.
    // A frame paired with the wrong pulse is off by a whole period.
    EXPECT_LT(AngleDiff(ShownAngle(f.frame), f.angle_deg), 0.2) << "frame " << k << (f.reshot ? " (re-shot)" : "");
  }
}

// Frames that come later than a turn waits for (a camera, or this simulator on a loaded
// machine, falling behind) stay in the camera's queue. A re-shot must take its own frame, not
// the oldest one waiting: seen on a busy machine as 25 re-shots each showing another angle.
TEST(ScanAcquisition, AFrameLeftInTheQueueIsNotTakenForAReShot) {
  SimScan s = Start({});
  ASSERT_TRUE(s.table && s.camera);
  acquire::TurnOptions t;
  t.settle_s = 0.2;
  // A frame at 100 degrees that nobody takes: it waits in the camera's queue.
  ASSERT_TRUE(s.table->Goto(100, false, 1.2));
  ASSERT_TRUE(s.table->WaitUntilIdle(std::chrono::seconds(30), {}));
  ASSERT_TRUE(s.table->WriteCoil(reg::CO_TRIGGER_TEST, true));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  uint32_t next_pulse = s.table->ReadStatus()->trigger_count;
  std::vector<plc::TriggerPulse> log;
  auto shot = acquire::ShootAt(*s.camera, *s.table, 200, 20, t, next_pulse, log);
  ASSERT_TRUE(shot) << shot.error().message;
  EXPECT_LT(AngleDiff(shot->angle_deg, 200), 0.05);
  EXPECT_LT(AngleDiff(ShownAngle(shot->frame), 200), 0.2) << "the re-shot shows " << ShownAngle(shot->frame) << " deg";
}

TEST(ScanAcquisition, AFrameTheCameraMissedIsReshotAtItsAngle) {
  rigsim::RigSimOptions o;
  o.drop_pulses = {5, 36};  // one mid-turn, and the last one
  SimScan s = Start(o);
  ASSERT_TRUE(s.table && s.camera);
  auto turn = TurnOf36(s);
  ASSERT_TRUE(turn) << turn.error().message;
  EXPECT_TRUE(turn->failure.empty()) << turn->failure;
  // The two dropped pulses are re-shot; so is any frame lost on its own on a loaded 2-core
  // machine (a pulse that found the camera busy, a frame that came incomplete or too late for
  // its pulse). One or two such are weather; more would be a fault.
  EXPECT_GE(turn->reshot, 2);
  EXPECT_LE(turn->reshot, 4) << "overruns " << s.rig->overruns() << ", incomplete " << turn->incomplete_frames;
  EXPECT_TRUE(turn->missing.empty());
  ExpectEveryFrameShowsItsAngle(*turn);
  EXPECT_TRUE(turn->frames[4].reshot);
  EXPECT_TRUE(turn->frames[35].reshot);

  // Written as a scan folder and read back: 36 frames at 36 distinct angles.
  const std::string dir = testing::TempDir() + "/scan_reshot";
  std::filesystem::remove_all(dir);
  rig::RigFile rig = rig::LoadRigFile(PHENORIG_SOURCE_DIR "/rigs/sim.toml");
  ASSERT_TRUE(acquire::WriteScanFolder(dir, *turn, {"p1", "V3", "2026-01-05T09:00:00Z", s.camera->Info()}, rig, 36));
  auto back = store::ReadScanFolder(dir);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->frames.size(), 36u);
  EXPECT_EQ(back->camera.intrinsics.width, 320);  // the frames' size, intrinsics scaled to it
  EXPECT_DOUBLE_EQ(back->camera.intrinsics.fx, rig.camera.focal_px * 320 / rig.camera.width);
  // The turn's 36 pulses and a test pulse per re-shot (more, where a re-shot's own frame was lost).
  EXPECT_EQ(back->meta["trigger_log"].size(), turn->log.size());
  EXPECT_GE(turn->log.size(), 36u + turn->reshot);
}

// Seen once under CI load: the simulator, descheduled mid-turn, let its world clock (the
// controller's) slip a whole trigger period against the camera's, and every later frame was
// paired with the pulse before its own. The camera's stamps now follow the world's clock as a
// real camera's and controller's both follow physical time. The stall here slips it by 1.1
// periods (0.15 s at 10x time, less the 10 ms the simulator catches up at once).
TEST(ScanAcquisition, ASimulatorStalledMidTurnStillPairsEveryFrameWithItsPulse) {
  rigsim::RigSimOptions o;
  o.stall_at_pulse = 12;
  o.stall_s = 0.15;
  SimScan s = Start(o);
  ASSERT_TRUE(s.table && s.camera);
  auto turn = TurnOf36(s);
  ASSERT_TRUE(turn) << turn.error().message;
  EXPECT_TRUE(turn->failure.empty()) << turn->failure;
  EXPECT_LE(turn->reshot, 2) << "weather only, as above";
  ExpectEveryFrameShowsItsAngle(*turn);
  // The camera's crystal runs 30 ppm fast of the world's, and the pairing fits it.
  EXPECT_NEAR(turn->clock_rate, 1 + 30e-6, 5e-6);
}

TEST(ScanAcquisition, ACameraThatLeavesEndsTheTurnAndKeepsItsFrames) {
  rigsim::RigSimOptions o;
  o.disconnect_at_pulse = 10;
  SimScan s = Start(o);
  ASSERT_TRUE(s.table && s.camera);
  acquire::TurnOptions t;
  t.images = 36;
  auto turn = acquire::AcquireTurn(*s.camera, *s.table, t);
  ASSERT_TRUE(turn) << turn.error().message;
  EXPECT_NE(turn->failure.find("stopped answering"), std::string::npos) << turn->failure;
  EXPECT_EQ(turn->frames.size(), 9u);  // pulses 1-9 were exposed
  EXPECT_EQ(turn->reshot, 0);         // no re-shooting with the camera gone
  EXPECT_EQ(turn->missing.size(), 27u);
  const std::string dir = testing::TempDir() + "/scan_unplugged";
  std::filesystem::remove_all(dir);
  rig::RigFile rig = rig::LoadRigFile(PHENORIG_SOURCE_DIR "/rigs/sim.toml");
  ASSERT_TRUE(acquire::WriteScanFolder(dir, *turn, {"p1", "V3", "", {}}, rig, 36));
  EXPECT_FALSE(store::ReadScanFolder(dir)) << "a scan with missing frames does not verify";
  auto partial = store::ReadScanFolder(dir, /*allow_missing=*/true);
  ASSERT_TRUE(partial) << partial.error().message;
  EXPECT_EQ(partial->frames.size(), 9u);
  EXPECT_TRUE(partial->meta.contains("failure"));
}

TEST(ScanAcquisition, StopAndShootTakesEveryAngleStandingStill) {
  SimScan s = Start({});
  ASSERT_TRUE(s.table && s.camera);
  acquire::TurnOptions t;
  t.images = 8;
  t.settle_s = 0.1;
  auto turn = acquire::AcquireStopAndShoot(*s.camera, *s.table, t);
  ASSERT_TRUE(turn) << turn.error().message;
  EXPECT_TRUE(turn->failure.empty()) << turn->failure;
  ASSERT_EQ(turn->frames.size(), 8u);
  for (size_t k = 0; k < 8; ++k) {
    EXPECT_LT(AngleDiff(turn->frames[k].angle_deg, 45.0 * k), 0.05) << "frame " << k;
    // Standing still, the frame shows exactly the logged angle (to the 0.01 deg encoding).
    EXPECT_LT(AngleDiff(ShownAngle(turn->frames[k].frame), turn->frames[k].angle_deg), 0.02) << "frame " << k;
  }
  EXPECT_EQ(turn->log.size(), 8u) << "one logged pulse per shot";
}

// Standing at its angle, a shot whose frame is lost is fired again rather than failing the scan
// (a dropped packet on a real rig's network loses a frame the same way).
TEST(ScanAcquisition, AStopAndShootFrameLostOnTheWayIsShotAgainAtTheSameAngle) {
  acquire::TurnOptions t;
  t.settle_s = 0.1;
  t.frame_timeout = std::chrono::milliseconds(1500);
  {
    rigsim::RigSimOptions o;
    o.drop_pulses = {3};  // the third shot's first pulse finds no camera listening
    SimScan s = Start(o);
    ASSERT_TRUE(s.table && s.camera);
    t.images = 4;
    auto turn = acquire::AcquireStopAndShoot(*s.camera, *s.table, t);
    ASSERT_TRUE(turn) << turn.error().message;
    EXPECT_TRUE(turn->failure.empty()) << turn->failure;
    ASSERT_EQ(turn->frames.size(), 4u);
    EXPECT_LT(AngleDiff(turn->frames[2].angle_deg, 180.0), 0.05);
    EXPECT_LT(AngleDiff(ShownAngle(turn->frames[2].frame), turn->frames[2].angle_deg), 0.02);
    EXPECT_GE(turn->log.size(), 5u) << "the lost shot's pulse and the one that took it, both logged";
  }
  // With every try lost the shot fails, naming its angle: three pulses, then no more.
  rigsim::RigSimOptions all_lost;
  all_lost.drop_pulses = {1, 2, 3};
  SimScan lost = Start(all_lost);
  ASSERT_TRUE(lost.table && lost.camera);
  t.images = 1;
  auto failed = acquire::AcquireStopAndShoot(*lost.camera, *lost.table, t);
  ASSERT_TRUE(failed) << failed.error().message;
  EXPECT_NE(failed->failure.find("at 0.000000 deg"), std::string::npos) << failed->failure;
  EXPECT_NE(failed->failure.find("no frame within 1500 ms"), std::string::npos) << failed->failure;
  EXPECT_EQ(lost.table->ReadStatus()->trigger_count, 3u);
}

}  // namespace
}  // namespace phenorig
