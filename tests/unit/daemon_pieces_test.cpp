// The daemon's pieces on their own: the event bus, the schedules against a real store, and the
// uncertainty a measured trait is stored with.
#include <gtest/gtest.h>

#include <ctime>
#include <filesystem>
#include <thread>

#include "analysis/repeatability.hpp"
#include "daemon/event_bus.hpp"
#include "daemon/schedule_service.hpp"
#include "daemon/stored_uncertainty.hpp"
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


TEST(StoredUncertainty, TheRigsRepeatabilityStandsBeforeTheBootstrapAndTheBootstrapInWhereItHasNone) {
  auto db = FreshStore("uncertainty");
  ASSERT_TRUE(db);
  auto none = RigMeasurementErrors(*db);
  ASSERT_TRUE(none) << none.error().message;
  EXPECT_TRUE(none->empty()) << "an empty store knows no repeatability";
  // Three plants scanned three times each today (lifted and replaced between): their heights.
  const std::vector<std::vector<double>> heights = {{0.300, 0.304, 0.297}, {0.250, 0.247, 0.255}, {0.410, 0.402, 0.406}};
  for (size_t p = 0; p < heights.size(); ++p) {
    const std::string id = "R" + std::to_string(p);
    ASSERT_TRUE(db->AddPlant({id, "", "G"}));
    for (double h : heights[p]) {
      auto scan = db->CreateScan(id, "V3", id + std::to_string(h), 36);
      ASSERT_TRUE(scan);
      ASSERT_TRUE(db->StoreTraits(*scan, {}, {{"plant_height_m", {h, "m"}}}));
    }
  }
  auto sem = RigMeasurementErrors(*db);
  ASSERT_TRUE(sem) << sem.error().message;
  auto direct = analysis::MeasureRepeatability(heights);
  ASSERT_TRUE(direct);
  ASSERT_TRUE(sem->count("plant_height_m"));
  EXPECT_NEAR(sem->at("plant_height_m"), direct->sem, 1e-12) << "the SEM of the same repeats";
  EXPECT_EQ(sem->size(), 1u) << "only the trait with repeats";

  const std::vector<MeasuredTrait> measured = {{"plant_height_m", "m", 0.31, 0.0008},
                                               {"convex_hull_volume_m3", "m3", 0.002, 0.00004},
                                               {"voxel_area_m2", "m2", 0.05, std::nullopt},
                                               {"leaf_count", "1", 7, 0.9},
                                               {"haun_stage", "1", 3.4, 0.2},
                                               {"tiller_count", "1", 2, std::nullopt}};
  const auto chosen = ChooseUncertainty(measured, {{"plant_height_m", 0.004}, {"leaf_count", 0.3}});
  ASSERT_EQ(chosen.size(), 4u) << "voxel_area_m2 and tiller_count have neither";
  EXPECT_EQ(chosen.at("plant_height_m").source, "repeatability");
  EXPECT_DOUBLE_EQ(chosen.at("plant_height_m").sd, 0.004);
  EXPECT_EQ(chosen.at("convex_hull_volume_m3").source, "bootstrap");
  EXPECT_DOUBLE_EQ(chosen.at("convex_hull_volume_m3").sd, 0.00004);
  EXPECT_EQ(chosen.at("leaf_count").source, "repeatability") << "the rig's repeats before the job's own bootstrap";
  EXPECT_DOUBLE_EQ(chosen.at("leaf_count").sd, 0.3);
  EXPECT_EQ(chosen.at("haun_stage").source, "bootstrap") << "the organ step's bootstrap where the rig has no repeats";
}

}  // namespace
}  // namespace phenorig::daemon
