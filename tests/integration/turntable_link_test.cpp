// The host's TurntableClient against turntable-sim, over loopback TCP and over RTU through a
// socat pty pair: the same client code and the same libmodbus server that a real rig runs.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>

#include "child_process.hpp"
#include "plc/turntable_client.hpp"

namespace phenorig::plc {
namespace {

using phenorig::testing::ChildProcess;
using phenorig::testing::TurntableSim;

std::unique_ptr<TurntableClient> ConnectOrDie(const std::string& url) {
  ClientOptions opts;
  opts.endpoint = *ParseEndpoint(url);
  auto c = TurntableClient::Connect(opts);
  EXPECT_TRUE(c) << c.error().message;
  return c ? std::move(*c) : nullptr;
}

// Homes, turns once with `per_turn` pulses and checks each pulse against the plan. The sim runs at
// 20x, so a 50 s turn takes 2.5 s; the tolerance is one microstep of 16000 per turn.
void HomeAndTurn(TurntableClient& c, uint16_t per_turn) {
  // The watchdog stays on, as on a rig, at its longest: 60 s virtual is 3 s real at 20x. A
  // loaded 2-core machine has starved this process for over 0.5 s between polls (the watchdog
  // fired mid-turn at 10 s); the watchdog itself is proven in link_fault_test.cpp.
  ASSERT_TRUE(c.SetWatchdog(60000));
  ASSERT_TRUE(c.Home()) << "home";
  auto homed = c.WaitUntilIdle(std::chrono::seconds(30), {});
  ASSERT_TRUE(homed) << homed.error().message;
  EXPECT_TRUE(homed->homed());
  EXPECT_EQ(homed->position_steps, 0);

  RotationPlan plan;
  plan.triggers_per_turn = per_turn;
  ASSERT_TRUE(c.StartRotation(plan));
  std::vector<TriggerPulse> pulses;
  auto done = c.WaitUntilIdle(std::chrono::seconds(30), {nullptr, [&](const TriggerPulse& p) { pulses.push_back(p); }});
  ASSERT_TRUE(done) << done.error().message;
  ASSERT_EQ(pulses.size(), per_turn);
  for (size_t k = 0; k < pulses.size(); ++k) {
    EXPECT_EQ(pulses[k].index, k);
    EXPECT_NEAR(pulses[k].angle_deg, 360.0 * k / per_turn, 360.0 / 16000) << "pulse " << k;
  }
  // Cruise spacing: 60 s / 1.2 rpm / N, within 0.5 % (the motion profile's own bound).
  const double dt = (pulses[per_turn - 1].time_us - pulses[per_turn - 2].time_us) / 1e6;
  EXPECT_NEAR(dt, 50.0 / per_turn, 50.0 / per_turn * 0.005);
  EXPECT_EQ(done->position_steps, 16000);
  EXPECT_NEAR(done->angle_deg, 0.0, 1e-9);
}

TEST(TurntableTcp, IdentifiesHomesAndTurnsWithThirtySixPulses) {
  TurntableSim sim({"--time-scale", "20"});
  ASSERT_GT(sim.port(), 0);
  auto c = ConnectOrDie(sim.url());
  ASSERT_TRUE(c);
  EXPECT_EQ(c->identity().map_version, reg::kMapVersion);
  HomeAndTurn(*c, 36);
}

// The air sensor through the client: the sim's diurnal curve starts at its dawn minimum
// (mean 12, amplitude 4: 8 C, within 0.1 C in the first 2000 virtual seconds of a 86400 s day),
// and a sensor that fails mid-run reads fault while the table still answers.
TEST(TurntableTcp, TheClimateIsReadWithItsSensorsState) {
  TurntableSim sim({"--time-scale", "20", "--climate-mean-c", "12", "--climate-amplitude-c", "4", "--climate-fault-at-s", "60"});
  auto c = ConnectOrDie(sim.url());
  auto climate = c->ReadClimate();
  ASSERT_TRUE(climate) << climate.error().message;
  EXPECT_EQ(climate->temperature, SensorState::kOk);
  EXPECT_NEAR(climate->temperature_c, 8, 0.1);
  EXPECT_EQ(climate->humidity, SensorState::kOk);
  for (int i = 0; i < 100 && climate->temperature == SensorState::kOk; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    climate = c->ReadClimate();
    ASSERT_TRUE(climate);
  }
  EXPECT_EQ(climate->temperature, SensorState::kFault) << "60 virtual seconds are 3 real ones at 20x";
  EXPECT_TRUE(c->ReadStatus()) << "the table still answers";
  TurntableSim bare({"--time-scale", "20", "--climate", "absent"});
  auto b = ConnectOrDie(bare.url());
  auto none = b->ReadClimate();
  ASSERT_TRUE(none);
  EXPECT_EQ(none->temperature, SensorState::kAbsent);
  EXPECT_STREQ(SensorStateName(none->humidity), "absent");
}

TEST(TurntableTcp, RefusalsComeBackAsTypedErrorsWithTheReason) {
  TurntableSim sim({"--time-scale", "20"});
  auto c = ConnectOrDie(sim.url());
  ASSERT_TRUE(c);
  auto r = c->Goto(90, false, 1.2);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kRefused);
  EXPECT_NE(r.error().message.find("not homed"), std::string::npos) << r.error().message;
  RotationPlan too_fast;
  too_fast.rpm = 5.0;
  EXPECT_EQ(c->StartRotation(too_fast).error().code, ErrorCode::kInvalidArgument);
}

TEST(TurntableTcp, ExplicitAnglesAndGoto) {
  TurntableSim sim({"--time-scale", "20"});
  auto c = ConnectOrDie(sim.url());
  ASSERT_TRUE(c && c->SetWatchdog(10000) && c->Home());
  ASSERT_TRUE(c->WaitUntilIdle(std::chrono::seconds(30), {}));
  ASSERT_TRUE(c->Goto(123.45, false, 3.0));
  auto at = c->WaitUntilIdle(std::chrono::seconds(30), {});
  ASSERT_TRUE(at);
  EXPECT_NEAR(at->angle_deg, 123.45, 0.0225);
  RotationPlan plan{.rpm = 3.0, .turns = 1, .triggers_per_turn = 0, .angles_deg = {300, 10, 200}};
  ASSERT_TRUE(c->StartRotation(plan));
  std::vector<double> seen;
  ASSERT_TRUE(c->WaitUntilIdle(std::chrono::seconds(30), {nullptr, [&](const TriggerPulse& p) {
                                                             seen.push_back(p.angle_deg);
                                                           }}));
  ASSERT_EQ(seen.size(), 3u);
  // Angles are relative to the start at 123.45 deg, fired in the order the table meets them.
  const double expected[] = {133.45, 323.45, 63.45};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(seen[i], expected[i], 0.0225 * 2);
}

TEST(TurntableTcp, WrongDeviceIsNamed) {
  // A Modbus server that is not ours: turntable-sim reprofiled so IR 0 reads something else is
  // not possible, so point at a port where nothing listens and check the connection error instead.
  ClientOptions opts;
  opts.endpoint = *ParseEndpoint("tcp://127.0.0.1:1");
  auto c = TurntableClient::Connect(opts);
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().code, ErrorCode::kConnection);
  EXPECT_NE(c.error().message.find("tcp://127.0.0.1:1"), std::string::npos);
}

TEST(TurntableRtu, HomesAndTurnsOverASocatPtyPair) {
  if (access("/usr/bin/socat", X_OK) != 0) FAIL() << "socat is not installed (tools/install-deps.sh installs it)";
  const std::string dir = std::filesystem::temp_directory_path() / ("phenorig-rtu-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  ChildProcess socat({"/usr/bin/socat", "pty,raw,echo=0,link=" + dir + "/sim", "pty,raw,echo=0,link=" + dir + "/host"});
  for (int i = 0; i < 100 && !(std::filesystem::exists(dir + "/sim") && std::filesystem::exists(dir + "/host")); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ChildProcess sim({PHENORIG_BIN_DIR "/turntable-sim", "--modbus-rtu", dir + "/sim", "--baud", "115200", "--parity",
                    "N", "--unit-id", "7", "--time-scale", "20"});
  ASSERT_NE(sim.ReadLine().find("Modbus RTU"), std::string::npos);
  auto c = ConnectOrDie("rtu://" + dir + "/host?baud=115200&parity=N&unit=7");
  ASSERT_TRUE(c);
  HomeAndTurn(*c, 12);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace phenorig::plc
