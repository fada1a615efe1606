// The rig's database (host/store/database.hpp): migrations, plants and their CSV import, scans
// through their states, the persisted job queue across a restart, traits by plant and genotype.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <atomic>
#include <cmath>
#include <map>
#include <filesystem>
#include <fstream>
#include <thread>

#include "sched/schedule.hpp"
#include "store/database.hpp"
#include "util/clock.hpp"
#include "schedule_now.hpp"

namespace phenorig::store {
namespace {
namespace fs = std::filesystem;

std::string FreshPath(const std::string& name) {
  const std::string path = ::testing::TempDir() + "/phenorig_db_" + name + ".sqlite";
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path + suffix);
  return path;
}

TEST(Database, CreatesTheLatestSchemaAndReopensWithoutMigratingAgain) {
  const std::string path = FreshPath("schema");
  {
    auto db = Database::Open(path);
    ASSERT_TRUE(db) << db.error().message;
    EXPECT_EQ((*db)->schema_version(), Database::LatestSchemaVersion());
    ASSERT_TRUE((*db)->AddPlant({"P1", "", "Williams 82", "control", "A1", "2026-11-02", "V3"}));
  }
  auto again = Database::Open(path);
  ASSERT_TRUE(again) << again.error().message;
  auto plants = (*again)->ListPlants();
  ASSERT_TRUE(plants);
  ASSERT_EQ(plants->size(), 1u);
  EXPECT_EQ((*plants)[0].barcode, "P1") << "no barcode given: the id is the barcode";
}

TEST(Database, RefusesADatabaseFromANewerPhenorig) {
  const std::string path = FreshPath("newer");
  { ASSERT_TRUE(Database::Open(path)); }
  {
    // What a later version would leave behind.
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(raw, "PRAGMA user_version = 99", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(raw);
  }
  auto db = Database::Open(path);
  ASSERT_FALSE(db);
  EXPECT_NE(db.error().message.find("schema version 99 is newer"), std::string::npos) << db.error().message;
}

TEST(Database, PlantsAreFoundByIdOrBarcodeAndNotRegisteredTwice) {
  auto db = Database::Open(FreshPath("plants"));
  ASSERT_TRUE(db);
  ASSERT_TRUE((*db)->AddPlant({"P1", "4006381333931", "Williams 82", "", "", "", "V2"}));
  auto by_barcode = (*db)->FindPlant("4006381333931");
  ASSERT_TRUE(by_barcode && *by_barcode);
  EXPECT_EQ((*by_barcode)->id, "P1");
  auto twice = (*db)->AddPlant({"P1"});
  ASSERT_FALSE(twice);
  EXPECT_EQ(twice.error().message, "plant P1 is already registered");
  ASSERT_TRUE((*db)->SetPlantStage("P1", "V4"));
  EXPECT_EQ((*(*db)->FindPlant("P1"))->stage, "V4");
  EXPECT_FALSE((*db)->SetPlantStage("P9", "V4"));
}

TEST(Database, CsvImportIsAllOrNothingAndNamesTheBadLine) {
  auto db = Database::Open(FreshPath("csv"));
  ASSERT_TRUE(db);
  const std::string good = ::testing::TempDir() + "/plants_good.csv";
  std::ofstream(good) << "id,genotype,treatment,sowing_date,stage\nS1,\"Zhonghuang 13, line 2\",drought,2026-10-01,V1\nS2,Williams 82,control,2026-10-01,V1\n";
  auto n = (*db)->ImportPlantsCsv(good);
  ASSERT_TRUE(n) << n.error().message;
  EXPECT_EQ(*n, 2);
  EXPECT_EQ((*(*db)->FindPlant("S1"))->genotype, "Zhonghuang 13, line 2") << "quoted commas stay in the field";

  const std::string bad_date = ::testing::TempDir() + "/plants_bad.csv";
  std::ofstream(bad_date) << "id,sowing_date\nS3,2026-10-01\nS4,01/10/2026\n";
  auto bad = (*db)->ImportPlantsCsv(bad_date);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, bad_date + ":3: sowing_date '01/10/2026' is not YYYY-MM-DD");
  EXPECT_FALSE((*(*db)->FindPlant("S3")).has_value()) << "nothing of a bad file is imported";

  const std::string dup = ::testing::TempDir() + "/plants_dup.csv";
  std::ofstream(dup) << "id\nS5\nS1\n";
  auto d = (*db)->ImportPlantsCsv(dup);
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error().message, dup + ": plant S1: already registered (or its barcode is): nothing imported");
  EXPECT_EQ(d.error().code, ErrorCode::kInvalidArgument) << "the operator's mistake, not the store's";
  EXPECT_FALSE((*(*db)->FindPlant("S5")).has_value()) << "the transaction rolled back";

  const std::string typo = ::testing::TempDir() + "/plants_typo.csv";
  std::ofstream(typo) << "id,genotpye\nS6,x\n";
  auto t = (*db)->ImportPlantsCsv(typo);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find(":1: unknown column 'genotpye'"), std::string::npos) << t.error().message;
}

TEST(Database, PlantFieldsAreBoundedAndCheckedEveryWayIn) {
  auto db = Database::Open(FreshPath("fields"));
  ASSERT_TRUE(db);
  auto refused = [&](const Plant& p) {
    auto ok = (*db)->AddPlant(p);
    return ok ? std::string("added") : ok.error().message;
  };
  EXPECT_EQ(refused({std::string(10 << 20, 'a')}), "plant id '" + std::string(60, 'a') + "...' is 10485760 characters long (at most 64)");
  EXPECT_EQ(refused({"../x"}), "plant id '../x' may hold only letters, digits, '.', '_' and '-', and not start with '.'");
  EXPECT_EQ(refused({"a/b"}), "plant id 'a/b' may hold only letters, digits, '.', '_' and '-', and not start with '.'");
  EXPECT_EQ(refused({"P1", "has space"}), "barcode 'has space' must be at most 64 printable ASCII characters without spaces");
  EXPECT_EQ(refused({"P1", "", "\xff\xfe"}), "genotype '\\xff\\xfe' is not valid UTF-8");
  EXPECT_EQ(refused({"P1", "", "\xed\xa0\x80"}), "genotype '\\xed\\xa0\\x80' is not valid UTF-8") << "a lone surrogate";
  EXPECT_EQ(refused({"P1", "", "a\tb"}), "genotype 'a\\x09b' holds a control character");
  EXPECT_EQ(refused({"P1", "", "", "", "", "2026-02-30"}), "sowing_date '2026-02-30' is not YYYY-MM-DD");
  EXPECT_EQ(refused({"P1", "", "Zhonghuang 13 \xe4\xb8\xad", "", "", "2028-02-29"}), "added") << "UTF-8 names and leap days";
  auto csv = [](std::string_view text) {
    auto plants = ParsePlantsCsv("up.csv", text);
    return plants ? std::to_string(plants->size()) + " plants" : plants.error().message;
  };
  EXPECT_EQ(csv("\xEF\xBB\xBFid,genotype\nA,x\n"), "1 plants") << "a spreadsheet's byte order mark";
  EXPECT_EQ(csv(std::string("id\nA\nB\0C\n", 10)), "up.csv:3: a NUL byte: not a CSV text file");
  EXPECT_EQ(csv("id\nA\nA\n"), "up.csv:3: plant A appears twice in the file");
  EXPECT_EQ(csv("id,id\nA,A\n"), "up.csv:1: column 'id' appears twice");
  EXPECT_EQ(csv("id\n" + std::string(100, 'x') + "\n"), "up.csv:2: plant id '" + std::string(60, 'x') + "...' is 100 characters long (at most 64)");
  EXPECT_EQ(csv(std::string(17 << 20, ' ')), "up.csv: 17825792 bytes is more than an import takes (16 MiB); split it");
  std::string many = "id\n";
  for (int i = 0; i < 200001; ++i) many += "p" + std::to_string(i) + "\n";
  EXPECT_EQ(csv(many), "up.csv: more than 200000 lines; split it");
}

// The daemon's threads share one store: the HTTP workers add plants, import CSVs and make
// schedules while the job thread claims and finishes jobs in IMMEDIATE transactions. Every write
// must land, once, and the file stay whole.
TEST(Database, WritesFromManyThreadsAtOnceAllLandAndTheFileStaysWhole) {
  const std::string path = FreshPath("threads");
  auto db = Database::Open(path);
  ASSERT_TRUE(db);
  Database& store = **db;
  ASSERT_TRUE(store.AddPlant({"seed"}));
  auto scan = store.CreateScan("seed", "V1", "", 36, ScanState::kStored);
  ASSERT_TRUE(scan);
  constexpr int kEach = 150;
  for (int i = 0; i < kEach; ++i) ASSERT_TRUE(store.EnqueueJob("recon", *scan));
  std::atomic<int> failures{0}, jobs_done{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 3; ++t)  // three HTTP workers adding plants
    threads.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i)
        if (!store.AddPlant({"p" + std::to_string(t) + "_" + std::to_string(i), "", "G" + std::to_string(t)})) ++failures;
    });
  threads.emplace_back([&] {  // a worker importing CSV uploads
    for (int i = 0; i < 30; ++i) {
      std::vector<Plant> batch;
      for (int k = 0; k < 5; ++k) batch.push_back({"csv" + std::to_string(i) + "_" + std::to_string(k)});
      if (!store.ImportPlants(batch, "upload")) ++failures;
    }
  });
  threads.emplace_back([&] {  // a worker making schedules
    for (int i = 0; i < 50; ++i)
      if (!store.AddSchedule({0, "s" + std::to_string(i), {"seed"}, {}, 1, 9 * 60})) ++failures;
  });
  threads.emplace_back([&] {  // the job thread
    while (jobs_done < kEach) {
      auto job = store.ClaimJob();
      if (!job) {
        ++failures;
        break;
      }
      if (!*job) continue;
      if (!store.FinishJob((*job)->id, true)) ++failures;
      ++jobs_done;
    }
  });
  for (auto& th : threads) th.join();
  EXPECT_EQ(failures.load(), 0);
  auto plants = store.ListPlants();
  ASSERT_TRUE(plants);
  EXPECT_EQ(plants->size(), 1u + 3 * kEach + 30 * 5);
  auto schedules = store.ListSchedules();
  ASSERT_TRUE(schedules);
  EXPECT_EQ(schedules->size(), 50u);
  auto jobs = store.ListJobs();
  ASSERT_TRUE(jobs);
  for (const Job& j : *jobs) EXPECT_EQ(j.state, JobState::kDone) << "job " << j.id;
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  sqlite3_stmt* q = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(raw, "PRAGMA integrity_check", -1, &q, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(q), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(q, 0)), "ok");
  sqlite3_finalize(q);
  sqlite3_close(raw);
}

// Back to version 4: the scans' turn times (v10), the plants' species (v9), the climate log (v7),
// organ values (v6) and measurements (v5, with v8's uncertainty and calibration columns) undone.
constexpr const char* kUndoMeasurements =
    "ALTER TABLE scans DROP COLUMN acquired_utc; ALTER TABLE plants DROP COLUMN species; DROP TABLE climate_samples; DROP TABLE organ_values; DROP VIEW traits; DROP TABLE trait_values; DROP TABLE measurements; ALTER TABLE scans DROP COLUMN missed; "
    "CREATE TABLE traits (scan_id INTEGER NOT NULL REFERENCES scans(id), name TEXT NOT NULL, value REAL, unit TEXT, "
    "PRIMARY KEY (scan_id, name)); PRAGMA user_version = 4";

TEST(Database, AVersion4DatabaseKeepsItsTraitsAsTheFirstMeasurementOfEachScan) {
  const std::string path = FreshPath("v4");
  int64_t scan = 0;
  {
    auto db = Database::Open(path);
    ASSERT_TRUE(db);
    ASSERT_TRUE((*db)->AddPlant({"OLD1", "", "Williams 82"}));
    auto id = (*db)->CreateScan("OLD1", "V3", "a", 36);
    ASSERT_TRUE(id);
    scan = *id;
  }
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(raw, kUndoMeasurements, nullptr, nullptr, nullptr), SQLITE_OK);
    const std::string rows = "INSERT INTO traits VALUES (" + std::to_string(scan) + ", 'plant_height_m', 0.27, 'm'), (" +
                             std::to_string(scan) + ", 'convex_hull_volume_m3', 0.0025, 'm3')";
    ASSERT_EQ(sqlite3_exec(raw, rows.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(raw);
  }
  auto db = Database::Open(path);
  ASSERT_TRUE(db) << db.error().message;
  auto rows = (*db)->QueryTraits({});
  ASSERT_TRUE(rows);
  ASSERT_EQ(rows->size(), 2u);
  auto m = (*db)->ListMeasurements(scan);
  ASSERT_TRUE(m);
  ASSERT_EQ(m->size(), 1u);
  EXPECT_EQ((*m)[0].job_id, 0);
  EXPECT_EQ((*m)[0].options, "stored before measurements kept their provenance");
  // The old table's name still reads, now as the view of each scan's latest measurement.
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  int count = 0;
  ASSERT_EQ(sqlite3_exec(raw, "SELECT count(*) FROM traits", [](void* c, int, char** v, char**) { *static_cast<int*>(c) = std::atoi(v[0]); return 0; },
                         &count, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  EXPECT_EQ(count, 2);
}

TEST(Database, AVersion2DatabaseIsMigratedKeepingItsPlants) {
  const std::string path = FreshPath("v2");
  {
    auto db = Database::Open(path);
    ASSERT_TRUE(db);
    ASSERT_TRUE((*db)->AddPlant({"OLD1", "", "Williams 82"}));
  }
  {
    // Undo migrations 5, 4 and 3 by hand: what a rig that ran the version before groups has on disk.
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(raw, kUndoMeasurements, nullptr, nullptr, nullptr), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(raw, "ALTER TABLE jobs DROP COLUMN spec; ALTER TABLE jobs DROP COLUMN backend; "
                                "ALTER TABLE jobs DROP COLUMN backend_id; ALTER TABLE jobs DROP COLUMN reason; "
                                "DROP INDEX plants_by_group; ALTER TABLE plants DROP COLUMN plant_group; "
                                "ALTER TABLE schedules DROP COLUMN plant_groups; PRAGMA user_version = 2",
                           nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(raw);
  }
  auto db = Database::Open(path);
  ASSERT_TRUE(db) << db.error().message;
  EXPECT_EQ((*db)->schema_version(), Database::LatestSchemaVersion());
  auto old = (*db)->FindPlant("OLD1");
  ASSERT_TRUE(old && *old);
  EXPECT_EQ((*old)->genotype, "Williams 82");
  EXPECT_EQ((*old)->group, "") << "plants from before groups are in none";
}

// Seen once in CI: a one-off slot asked for "in a second" was posted as the seconds turned; the
// schedule counted slots from after its own second, and the slot never came.
TEST(Database, AOneOffSlotOfTheSecondTheScheduleIsMadeInStillComes) {
  auto db = Database::Open(FreshPath("once_now"));
  ASSERT_TRUE(db);
  ASSERT_TRUE((*db)->AddPlant({"N1", "", "", "", "", "", "V1", ""}));
  const sched::Schedule s = phenorig::testing::OnceNow({"N1"}, "");
  const std::string& local = s.once_local;
  ASSERT_TRUE((*db)->AddSchedule(s));
  auto stored = (*db)->ListSchedules();
  ASSERT_TRUE(stored && stored->size() == 1u);
  const auto checked = sched::ParseUtcIso((*stored)[0].checked_utc);
  ASSERT_TRUE(checked);
  // The daemon's next check looks at (checked, its now]: the slot is in it, in whichever second
  // the insert and the check ran.
  EXPECT_EQ(sched::SlotsBetween((*stored)[0], *checked, std::time(nullptr)).size(), 1u) << local;
}

TEST(Database, ASchedulesGroupsResolveToTheirMembersWhenTheSlotComes) {
  auto db = Database::Open(FreshPath("groups"));
  ASSERT_TRUE(db);
  const std::string csv = ::testing::TempDir() + "/plants_groups.csv";
  std::ofstream(csv) << "id,group\nG1,drought\nG2,drought\nC1,control\n";
  ASSERT_TRUE((*db)->ImportPlantsCsv(csv));
  sched::Schedule s;
  s.name = "monday drought";
  s.weekday = 1;
  s.plants = {"C1", "G2"};
  s.groups = {"drought"};
  ASSERT_TRUE((*db)->AddSchedule(s));
  ASSERT_TRUE((*db)->AddPlant({"G3", "", "", "", "", "", "V1", "drought"})) << "a plant joins the group after the schedule";
  auto stored = (*db)->ListSchedules();
  ASSERT_TRUE(stored && stored->size() == 1u);
  EXPECT_EQ((*stored)[0].groups, std::vector<std::string>{"drought"});
  auto plants = (*db)->ScheduledPlants((*stored)[0]);
  ASSERT_TRUE(plants);
  EXPECT_EQ(*plants, (std::vector<std::string>{"C1", "G2", "G1", "G3"})) << "named plants first, then members, each once";

  sched::Schedule typo = s;
  typo.plants.clear();
  typo.groups = {"droght"};
  auto refused = (*db)->AddSchedule(typo);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message, "no plant is in group 'droght' (set it with `phenorig plants add --group`)");
}

TEST(Database, AfterARestartInterruptedScansFailAndRunningJobsRunAgainOnce) {
  const std::string path = FreshPath("restart");
  int64_t scan = 0, job = 0;
  {
    auto db = Database::Open(path);
    ASSERT_TRUE(db);
    ASSERT_TRUE((*db)->AddPlant({"P1"}));
    auto s = (*db)->CreateScan("P1", "V3", "scans/P1/2026-12-14_1", 36);
    ASSERT_TRUE(s);
    scan = *s;
    ASSERT_TRUE((*db)->SetScanState(scan, ScanState::kAcquiring));
    auto stored = (*db)->CreateScan("P1", "V3", "scans/P1/2026-12-07_1", 36);
    ASSERT_TRUE((*db)->SetScanState(*stored, ScanState::kStored, "", 36));
    auto j = (*db)->EnqueueJob("recon", *stored);
    ASSERT_TRUE(j);
    job = *j;
    auto claimed = (*db)->ClaimJob();
    ASSERT_TRUE(claimed && *claimed);
    EXPECT_EQ((*claimed)->id, job);
    // ... and the daemon dies here (the database object goes without finishing anything).
  }
  auto db = Database::Open(path);
  ASSERT_TRUE(db);
  auto failed = (*db)->FailInterruptedScans("the daemon stopped during the scan");
  ASSERT_TRUE(failed);
  EXPECT_EQ(*failed, 1) << "only the scan that was acquiring";
  auto s = (*db)->GetScan(scan);
  ASSERT_TRUE(s && *s);
  EXPECT_EQ((*s)->state, ScanState::kFailed);
  EXPECT_EQ((*s)->reason, "the daemon stopped during the scan");
  auto requeued = (*db)->RequeueInterruptedJobs();
  ASSERT_TRUE(requeued);
  EXPECT_EQ(*requeued, 1);
  auto again = (*db)->ClaimJob();
  ASSERT_TRUE(again && *again);
  EXPECT_EQ((*again)->id, job);
  EXPECT_EQ((*again)->attempts, 2);
  ASSERT_TRUE((*db)->FinishJob(job, true));
  EXPECT_FALSE((*db)->FinishJob(job, true)) << "a job finishes once";
  auto none = (*db)->ClaimJob();
  ASSERT_TRUE(none);
  EXPECT_FALSE(none->has_value()) << "nothing left to run";
}

TEST(Database, OrganValuesGoWithTheirMeasurementAndTheLatestIsQueried) {
  auto db = Database::Open(FreshPath("organs"));
  ASSERT_TRUE(db);
  ASSERT_TRUE((*db)->AddPlant({"A", "", "G1"}));
  auto scan = (*db)->CreateScan("A", "V3", "a", 36);
  ASSERT_TRUE(scan);
  ASSERT_TRUE((*db)->StoreTraits(*scan, {}, {{"leaf_count", {2, "1"}}},
                                 {{4, "leaf", "length_m", 0.061, "m", 0.002, "bootstrap"}, {4, "leaf", "width_m", 0.03, "m"},
                                  {0, "stem", "height_m", 0.2, "m"}}));
  auto first = (*db)->QueryOrgans({"A", "", "", ""});
  ASSERT_TRUE(first);
  ASSERT_EQ(first->size(), 3u);
  EXPECT_EQ((*first)[0].value.organ, "leaf") << "ordered by organ, instance, trait";
  EXPECT_EQ((*first)[0].value.name, "length_m");
  EXPECT_DOUBLE_EQ((*first)[0].value.value, 0.061);
  ASSERT_TRUE((*first)[0].value.uncertainty.has_value());
  EXPECT_DOUBLE_EQ(*(*first)[0].value.uncertainty, 0.002);
  EXPECT_EQ((*first)[0].value.uncertainty_source, "bootstrap");
  EXPECT_FALSE((*first)[1].value.uncertainty.has_value()) << "a value without one stays without";
  // Measured again (other settings): the query gives the new values only, the old are kept.
  ASSERT_TRUE((*db)->StoreTraits(*scan, {0, "0.1.0", "again"}, {{"leaf_count", {1, "1"}}}, {{7, "leaf", "length_m", 0.058, "m"}}));
  auto latest = (*db)->QueryOrgans({"A", "", "", ""});
  ASSERT_TRUE(latest);
  ASSERT_EQ(latest->size(), 1u);
  EXPECT_EQ((*latest)[0].value.instance, 7);
  TraitFilter every;
  every.every_measurement = true;
  EXPECT_EQ((*db)->QueryOrgans(every)->size(), 4u);
  EXPECT_TRUE((*db)->QueryOrgans({"B", "", "", ""})->empty());
}

TEST(Database, TheClimateLogKeepsMissingValuesAndIsQueriedByTime) {
  auto db = Database::Open(FreshPath("climate"));
  ASSERT_TRUE(db);
  ASSERT_TRUE((*db)->AddClimateSamples({{"2026-07-01T00:05:00Z", 21.5, 60.0, "ok", "controller"},
                                        {"2026-07-01T00:00:00Z", std::nullopt, std::nullopt, "unreachable", "controller"},
                                        {"2026-07-02T00:00:00Z", 19.0, std::nullopt, "ok", "logger.csv"}}));
  auto day = (*db)->QueryClimate("2026-07-01T00:00:00Z", "2026-07-02T00:00:00Z");
  ASSERT_TRUE(day);
  ASSERT_EQ(day->size(), 2u) << "the bound above is exclusive";
  EXPECT_EQ((*day)[0].status, "unreachable") << "oldest first";
  EXPECT_FALSE((*day)[0].temperature_c);
  EXPECT_DOUBLE_EQ(*(*day)[1].temperature_c, 21.5);
  auto all = (*db)->QueryClimate("", "");
  ASSERT_TRUE(all);
  EXPECT_EQ(all->back().source, "logger.csv");
  EXPECT_FALSE(all->back().humidity_pct);
}

TEST(Database, TraitsAreQueriedByPlantGenotypeAndDate) {
  auto db = Database::Open(FreshPath("traits"));
  ASSERT_TRUE(db);
  ASSERT_TRUE((*db)->AddPlant({"A", "", "G1"}));
  ASSERT_TRUE((*db)->AddPlant({"B", "", "G2"}));
  auto sa = (*db)->CreateScan("A", "V3", "a", 36);
  auto sb = (*db)->CreateScan("B", "V3", "b", 36);
  ASSERT_TRUE(sa && sb);
  ASSERT_TRUE((*db)->StoreTraits(*sa, {}, {{"plant_height_m", {0.27, "m"}}, {"convex_hull_volume_m3", {0.0025, "m3"}}}));
  ASSERT_TRUE((*db)->StoreTraits(*sb, {}, {{"plant_height_m", {0.31, "m"}}}));
  ASSERT_TRUE((*db)->StoreTraits(*sa, {0, "0.1.0", "--voxel-mm 2"}, {{"plant_height_m", {0.28, "m"}}}));
  auto g1 = (*db)->QueryTraits({"", "G1", "", ""});
  ASSERT_TRUE(g1);
  ASSERT_EQ(g1->size(), 1u) << "the latest measurement of the scan";
  EXPECT_DOUBLE_EQ((*g1)[0].value, 0.28);
  TraitFilter every;
  every.genotype = "G1";
  every.every_measurement = true;
  auto both = (*db)->QueryTraits(every);
  ASSERT_TRUE(both);
  ASSERT_EQ(both->size(), 3u) << "a re-measured scan keeps its earlier values beside the new";
  EXPECT_DOUBLE_EQ((*both)[0].value, 0.0025);
  EXPECT_DOUBLE_EQ((*both)[1].value, 0.27);
  EXPECT_NE((*both)[0].measurement_id, (*both)[2].measurement_id);
  auto m = (*db)->ListMeasurements(*sa);
  ASSERT_TRUE(m && m->size() == 2u);
  EXPECT_EQ((*m)[1].options, "--voxel-mm 2");
  EXPECT_EQ((*m)[1].program_version, "0.1.0");
  auto all = (*db)->QueryTraits({});
  ASSERT_TRUE(all);
  EXPECT_EQ(all->size(), 2u);
  auto future = (*db)->QueryTraits({"", "", "2999-01-01", ""});
  ASSERT_TRUE(future);
  EXPECT_TRUE(future->empty());
}

// A scheduled scan is made at its slot and waits for the plant; its traits are of the moment its
// first turn began, which a retried turn does not move. On the scaled clock a simulated season
// keeps, so that the moments differ by hours.
TEST(Database, AScansTraitsAreOfTheMomentItsTurnBegan) {
  auto db = Database::Open(FreshPath("acquired"));
  ASSERT_TRUE(db);
  ASSERT_TRUE((*db)->AddPlant({"A", "", "G1"}));
  const auto wall = WallSeconds;
  SetScaledClock(1778241600, 1, wall());  // 2026-05-08T12:00:00Z
  auto scan = (*db)->CreateScan("A", "V3", "a", 36, ScanState::kWaiting);
  ASSERT_TRUE(scan);
  SetScaledClock(1778250600, 1, wall());  // 14:30, the plant placed
  ASSERT_TRUE((*db)->SetScanState(*scan, ScanState::kHoming));
  ASSERT_TRUE((*db)->SetScanState(*scan, ScanState::kAcquiring));
  SetScaledClock(1778254200, 1, wall());  // 15:30, the turn retried
  ASSERT_TRUE((*db)->SetScanState(*scan, ScanState::kAcquiring));
  ASSERT_TRUE((*db)->StoreTraits(*scan, {}, {{"plant_height_m", {0.27, "m"}}}));
  auto record = (*db)->GetScan(*scan);
  ASSERT_TRUE(record && *record);
  EXPECT_EQ((**record).created_utc, "2026-05-08T12:00:00Z");
  EXPECT_EQ((**record).acquired_utc, "2026-05-08T14:30:00Z");
  auto rows = (*db)->QueryTraits({"A", "", "", ""});
  ASSERT_TRUE(rows && rows->size() == 1u);
  EXPECT_EQ((*rows)[0].date_utc, "2026-05-08T14:30:00Z");
  auto before = (*db)->QueryTraits({"A", "", "", "2026-05-08T13:00:00Z"});
  ASSERT_TRUE(before);
  EXPECT_TRUE(before->empty()) << "filtered by the same moment";
  const double now = wall();
  SetScaledClock(now, 1, now);  // the wall clock again, for the tests after this one
}

TEST(Database, APlantNamesItsSpeciesOrLeavesItToTheRig) {
  auto db = Database::Open(FreshPath("species"));
  ASSERT_TRUE(db);
  ASSERT_TRUE((*db)->AddPlant({"A", "", "G1", "", "", "", "", "", "cotton"}));
  ASSERT_TRUE((*db)->AddPlant({"B"}));
  EXPECT_EQ((*(*db)->FindPlant("A"))->species, "cotton");
  EXPECT_EQ((*(*db)->FindPlant("B"))->species, "") << "the rig file's species";
  Plant edited = **(*db)->FindPlant("B");
  edited.species = "wheat";
  ASSERT_TRUE((*db)->UpdatePlant(edited));
  EXPECT_EQ((*(*db)->FindPlant("B"))->species, "wheat");
  auto banana = (*db)->AddPlant({"C", "", "", "", "", "", "", "", "banana"});
  ASSERT_FALSE(banana);
  EXPECT_NE(banana.error().message.find("species 'banana' is not one phenorig knows (soybean, cotton, wheat, maize, sorghum, generic)"),
            std::string::npos)
      << banana.error().message;
  auto csv = ParsePlantsCsv("trial.csv", "id,species\nW1,wheat\nS1,\nX1,rice\n");
  ASSERT_FALSE(csv);
  EXPECT_EQ(csv.error().message.rfind("trial.csv:4: species 'rice'", 0), 0u) << csv.error().message;
  csv = ParsePlantsCsv("trial.csv", "id,species\nW1,wheat\nS1,\n");
  ASSERT_TRUE(csv);
  EXPECT_EQ((*csv)[0].species, "wheat");
  EXPECT_EQ((*csv)[1].species, "");
}

TEST(Database, ATraitKeepsItsUncertaintyAndAMeasurementItsCalibration) {
  auto db = Database::Open(FreshPath("uncertainty"));
  ASSERT_TRUE(db);
  ASSERT_TRUE((*db)->AddPlant({"A", "", "G1"}));
  auto scan = (*db)->CreateScan("A", "V3", "a", 36);
  ASSERT_TRUE(scan);
  const std::string calibration = R"({"hash":"fnv1a64:0123","path":"cam.toml","rms_px":0.21})";
  ASSERT_TRUE((*db)->StoreTraits(*scan, {0, "0.1.0", "spec", calibration},
                                 {{"plant_height_m", {0.27, "m"}}, {"voxel_area_m2", {0.05, "m2"}}, {"leaf_count", {4, "1"}}}, {},
                                 {{"plant_height_m", {0.0021, "bootstrap"}}, {"leaf_count", {0.4, "repeatability"}},
                                  {"voxel_area_m2", {std::nan(""), "bootstrap"}}}));
  auto rows = (*db)->QueryTraits({"A", "", "", ""});
  ASSERT_TRUE(rows);
  ASSERT_EQ(rows->size(), 3u);
  std::map<std::string, TraitRow> by_name;
  for (const auto& r : *rows) by_name[r.name] = r;
  ASSERT_TRUE(by_name["plant_height_m"].uncertainty);
  EXPECT_DOUBLE_EQ(by_name["plant_height_m"].uncertainty->sd, 0.0021);
  EXPECT_EQ(by_name["plant_height_m"].uncertainty->source, "bootstrap");
  EXPECT_EQ(by_name["leaf_count"].uncertainty->source, "repeatability");
  EXPECT_FALSE(by_name["voxel_area_m2"].uncertainty) << "a NaN is no uncertainty: none is stored";
  auto m = (*db)->ListMeasurements(*scan);
  ASSERT_TRUE(m && m->size() == 1u);
  EXPECT_EQ((*m)[0].calibration, calibration);
  // Values stored without one (an import, or before uncertainties were kept) have none.
  ASSERT_TRUE((*db)->StoreTraits(*scan, {}, {{"plant_height_m", {0.28, "m"}}}));
  auto latest = (*db)->QueryTraits({"A", "", "", ""});
  ASSERT_TRUE(latest && latest->size() == 1u);
  EXPECT_FALSE((*latest)[0].uncertainty);
}

TEST(Database, AJobsTraitsAreStoredOnceHoweverOftenItIsFinished) {
  auto db = Database::Open(FreshPath("traits_once"));
  ASSERT_TRUE(db);
  ASSERT_TRUE((*db)->AddPlant({"A", "", "G1"}));
  auto scan = (*db)->CreateScan("A", "V3", "a", 36);
  ASSERT_TRUE(scan);
  auto job = (*db)->EnqueueJob("recon", *scan);
  ASSERT_TRUE(job);
  auto first = (*db)->StoreTraits(*scan, {*job, "0.1.0", "spec"}, {{"plant_height_m", {0.27, "m"}}});
  auto again = (*db)->StoreTraits(*scan, {*job, "0.1.0", "spec"}, {{"plant_height_m", {0.99, "m"}}});
  ASSERT_TRUE(first && again);
  EXPECT_EQ(*first, *again) << "a daemon that re-attached to a finished job stores nothing twice";
  TraitFilter every;
  every.every_measurement = true;
  auto rows = (*db)->QueryTraits(every);
  ASSERT_TRUE(rows);
  ASSERT_EQ(rows->size(), 1u);
  EXPECT_DOUBLE_EQ((*rows)[0].value, 0.27);
}

}  // namespace
}  // namespace phenorig::store
