// The simulated rig end to end at the hardware edge: the host's Modbus client turns the table
// with 36 trigger pulses while the Aravis driver takes hardware-triggered (Line0) frames; each
// frame k must show the table at the angle of the firmware's trigger-log entry k.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "camera/aravis/aravis_camera.hpp"
#include "plc/turntable_client.hpp"
#include "rig-sim/rig_sim.hpp"
#include "rig-sim/test_pattern.hpp"

namespace phenorig {
namespace {

TEST(RigSim, ThirtySixFramesPairWithTheirTriggerPulses) {
  rigsim::RigSimOptions o;
  o.turntable.server.tcp_host = "127.0.0.1";
  o.turntable.server.tcp_port = 0;
  o.turntable.time_scale = 10;  // a 50 s turn in 5 s, a pulse every 139 ms
  o.camera_serial = "PHENORIG-RIGT";
  o.genicam_xml = PHENORIG_SOURCE_DIR "/rigs/sim-camera.xml";
  auto rig = rigsim::RigSim::Start(o, rigsim::DrawTestPattern);
  ASSERT_TRUE(rig) << rig.error().message;
  (*rig)->RunInBackground();

  auto cam = camera::OpenAravisCamera((*rig)->camera_id());
  ASSERT_TRUE(cam) << cam.error().message;
  ASSERT_TRUE((*cam)->SetTrigger({camera::TriggerMode::kLine, "Line0", true}));
  ASSERT_TRUE((*cam)->SetRoi({0, 0, 320, 256}));  // small frames: see aravis_camera_test.cpp
  ASSERT_TRUE((*cam)->Start());

  plc::ClientOptions co;
  co.endpoint = *plc::ParseEndpoint((*rig)->turntable_url());
  auto table = plc::TurntableClient::Connect(co);
  ASSERT_TRUE(table) << table.error().message;
  ASSERT_TRUE((*table)->SetWatchdog(10000));

  // Frames on one thread, the Modbus client on this one (it must keep feeding the watchdog).
  struct Seen {
    double angle_deg;
    int pulse;
  };
  std::vector<Seen> frames;
  std::string frame_error;
  std::thread grabber([&] {
    for (int k = 0; k < 36; ++k) {
      auto f = (*cam)->Grab(std::chrono::milliseconds(3000));
      if (!f) {  // a pulse that found the camera busy (see below) leaves one frame fewer
        frame_error = "frame " + std::to_string(k) + ": " + f.error().message;
        return;
      }
      const uint8_t* p = f->rgb.data();  // test pattern header: angle (cdeg) and pulse, 16 bits each
      frames.push_back({((p[0] << 8) | p[3]) / 100.0, (p[6] << 8) | p[9]});
    }
  });
  ASSERT_TRUE((*table)->StartRotation({}));
  std::vector<plc::TriggerPulse> pulses;
  auto done = (*table)->WaitUntilIdle(std::chrono::seconds(60), {nullptr, [&](const plc::TriggerPulse& p) { pulses.push_back(p); }});
  grabber.join();
  ASSERT_TRUE(done) << done.error().message;
  ASSERT_EQ(pulses.size(), 36u);
  // Every pulse exposed a frame, or found the camera still busy with the last one: an overrun,
  // which the simulated camera counts and ignores as a real one does. On a loaded 2-core machine
  // (a pulse every 139 ms here) one or two happen now and then; more would be a fault.
  const uint32_t overruns = (*rig)->overruns();
  ASSERT_EQ(frames.size() + overruns, 36u) << frame_error;
  EXPECT_LE(overruns, 2u);
  for (size_t k = 0; k < frames.size(); ++k) {
    const int pulse = frames[k].pulse;
    ASSERT_TRUE(pulse >= 1 && pulse <= 36) << "frame " << k;
    if (k > 0) {
      EXPECT_GT(pulse, frames[k - 1].pulse) << "frames come in pulse order";
    }
    // The frame shows the physical angle latched with the pulse; the log has the commanded one.
    // They differ by the table's lag (10 ms at 7.2 deg/s: 0.07 deg) and the 0.01 deg encoding,
    // far inside one trigger period (10 deg).
    double d = std::abs(frames[k].angle_deg - pulses[pulse - 1].angle_deg);
    d = std::min(d, 360 - d);
    EXPECT_LT(d, 0.2) << "frame " << k;
  }
  (*rig)->Stop();
}

}  // namespace
}  // namespace phenorig
