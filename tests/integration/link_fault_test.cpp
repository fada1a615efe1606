// Faults on the link: a dropped Modbus link mid-turn makes the firmware's watchdog stop the
// table, and the host reports it; a jammed table and the e-stop come back as named faults.
#include <gtest/gtest.h>

#include "child_process.hpp"
#include "plc/turntable_client.hpp"

namespace phenorig::plc {
namespace {

using phenorig::testing::TurntableSim;

ClientOptions Options(const std::string& url, int retries) {
  ClientOptions o;
  o.endpoint = *ParseEndpoint(url);
  o.retries = retries;
  o.timeout_ms = 200;
  return o;
}

TEST(LinkFault, DroppedLinkMidTurnStopsTheTableWithinTheWatchdogTime) {
  // Virtual time at 20x: the link dies 10 s into the run and comes back at 40 s.
  TurntableSim sim({"--time-scale", "20", "--drop-link-at-s", "10", "--drop-link-for-s", "30"});
  auto c = TurntableClient::Connect(Options(sim.url(), 1));
  ASSERT_TRUE(c) << c.error().message;
  ASSERT_TRUE((*c)->SetWatchdog(3000));
  ASSERT_TRUE((*c)->StartRotation({}));
  double last_angle_seen = 0;
  auto r = (*c)->WaitUntilIdle(std::chrono::seconds(30),
                               {[&](const TurntableStatus& s) { last_angle_seen = s.angle_deg; }, nullptr});
  ASSERT_FALSE(r) << "the host must notice the link is gone";
  EXPECT_TRUE(r.error().code == ErrorCode::kConnection || r.error().code == ErrorCode::kTimeout) << r.error().message;
  EXPECT_NE(r.error().message.find("no answer from the turntable"), std::string::npos) << r.error().message;

  // Once the link is back, the controller tells what it did meanwhile.
  std::unique_ptr<TurntableClient> again;
  for (int i = 0; i < 100 && !again; ++i) {
    auto c2 = TurntableClient::Connect(Options(sim.url(), 0));
    if (c2) again = std::move(*c2);
    else std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(again) << "reconnect after the link came back";
  auto s = again->ReadStatus();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->state, State::kFault);
  EXPECT_EQ(s->fault, Fault::kWatchdog);
  EXPECT_FALSE(s->moving());
  // The link died at 10 s, when the table (7.2 deg/s after a 0.5 s ramp) was near 70 deg; the
  // watchdog allows 3 s more (21.6 deg). One poll interval of slack on each side.
  EXPECT_GT(s->angle_deg, 60.0);
  EXPECT_LT(s->angle_deg, 70.0 + 21.6 + 3.0);
  EXPECT_GE(s->angle_deg, last_angle_seen);
  // A fault must be cleared before the next turn, and then the table turns again.
  EXPECT_EQ(again->StartRotation({}).error().code, ErrorCode::kRefused);
  ASSERT_TRUE(again->ClearFaults());
  ASSERT_TRUE(again->StartRotation({.triggers_per_turn = 4}));
  EXPECT_TRUE(again->WaitUntilIdle(std::chrono::seconds(30), {}));
}

TEST(LinkFault, StallIsReportedAsAFollowingError) {
  TurntableSim sim({"--time-scale", "20", "--stall-at-deg", "100"});
  auto c = TurntableClient::Connect(Options(sim.url(), 2));
  ASSERT_TRUE(c && (*c)->SetWatchdog(10000));
  ASSERT_TRUE((*c)->StartRotation({}));
  auto r = (*c)->WaitUntilIdle(std::chrono::seconds(30), {});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kDeviceFault);
  EXPECT_NE(r.error().message.find("following error"), std::string::npos) << r.error().message;
  auto s = (*c)->ReadStatus();
  EXPECT_NEAR(s->angle_deg, 100.0, 400 * 360.0 / 16000 + 0.5) << "stopped within the following limit";
}

TEST(LinkFault, EstopInputStopsAndLatches) {
  TurntableSim sim({"--time-scale", "20", "--estop-at-s", "5", "--estop-release-s", "8"});
  auto c = TurntableClient::Connect(Options(sim.url(), 2));
  ASSERT_TRUE(c && (*c)->SetWatchdog(10000));
  ASSERT_TRUE((*c)->StartRotation({}));
  auto r = (*c)->WaitUntilIdle(std::chrono::seconds(30), {});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("e-stop pressed"), std::string::npos) << r.error().message;
  // Still latched after the button is released, until cleared.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ((*c)->ReadStatus()->fault, Fault::kEstopInput);
  ASSERT_TRUE((*c)->ClearFaults());
  EXPECT_EQ((*c)->ReadStatus()->state, State::kIdle);
}

}  // namespace
}  // namespace phenorig::plc
