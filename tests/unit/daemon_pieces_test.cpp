// The daemon's pieces on their own: the event bus, and the schedules against a real store.
#include <gtest/gtest.h>

#include <ctime>
#include <filesystem>
#include <thread>

#include "daemon/event_bus.hpp"
#include "daemon/schedule_service.hpp"
#include "schedule_now.hpp"

namespace phenorig::daemon {
namespace {
namespace fs = std::filesystem;

TEST(EventBus, EverySubscriberGetsEachEventStampedUntilItLeaves) {
  EventBus bus;
  std::vector<nlohmann::json> a, b;
  const int ia = bus.Subscribe([&](const nlohmann::json& e) { a.push_back(e); });
  bus.Subscribe([&](const nlohmann::json& e) { b.push_back(e); });
  bus.Emit({{"event", "scan"}, {"scan", 1}});
  bus.Unsubscribe(ia);
  bus.Emit({{"event", "scan"}, {"scan", 2}});
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[1]["scan"], 2);
  EXPECT_EQ(a[0]["time_utc"].get<std::string>().size(), std::string("2026-12-16T20:00:00Z").size()) << a[0];
}

std::unique_ptr<store::Database> FreshStore(const std::string& name) {
  const std::string path = ::testing::TempDir() + "/phenorig_sched_" + name + ".sqlite";
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path + suffix);
  auto db = store::Database::Open(path);
  return db ? std::move(*db) : nullptr;
}

using phenorig::testing::OnceNow;

TEST(ScheduleService, ADueSlotMakesAWaitingScanPerPlantWithItsStagesFrames) {
  auto db = FreshStore("due");
  ASSERT_TRUE(db);
  ASSERT_TRUE(db->AddPlant({"A", "", "", "", "", "", "V3", ""}));
  ASSERT_TRUE(db->AddPlant({"B", "", "", "", "", "", "R2", ""}));
  ASSERT_TRUE(db->AddSchedule(OnceNow({"A", "B"})));
  EventBus events;
  std::vector<nlohmann::json> seen;
  events.Subscribe([&](const nlohmann::json& e) { seen.push_back(e); });
  std::mutex sequence;
  ScheduleService schedules({20, 3600, {}}, *db, sequence, events);
  schedules.CheckNow();
  auto scans = db->ListScans();
  ASSERT_TRUE(scans);
  ASSERT_EQ(scans->size(), 2u);
  for (const auto& s : *scans) {
    EXPECT_EQ(s.state, store::ScanState::kWaiting);
    EXPECT_FALSE(s.missed);
    EXPECT_EQ(s.images_planned, s.plant_id == "B" ? 48 : 36) << "R stages take more frames";
  }
  EXPECT_EQ(seen.size(), 2u);
  schedules.CheckNow();
  EXPECT_EQ(db->ListScans()->size(), 2u) << "a slot makes its scans once";
}

TEST(ScheduleService, AWaitingScanNobodyServesInTimeIsMarkedMissed) {
  auto db = FreshStore("missed");
  ASSERT_TRUE(db);
  ASSERT_TRUE(db->AddPlant({"A", "", "", "", "", "", "V3", ""}));
  ASSERT_TRUE(db->AddSchedule(OnceNow({"A"})));
  EventBus events;
  std::mutex sequence;
  ScheduleService schedules({20, 1.0, {}}, *db, sequence, events);
  schedules.CheckNow();
  ASSERT_EQ(db->ListScans()->front().state, store::ScanState::kWaiting);
  std::this_thread::sleep_for(std::chrono::milliseconds(2100));  // past missed_after_s, in whole seconds of the store's clock
  schedules.CheckNow();
  const store::ScanRecord scan = db->ListScans()->front();
  EXPECT_EQ(scan.state, store::ScanState::kFailed);
  EXPECT_TRUE(scan.missed) << "marked, not told by its reason's words";
  EXPECT_NE(scan.reason.find("not placed on the table"), std::string::npos) << scan.reason;
}

}  // namespace
}  // namespace phenorig::daemon
