#include "database.hpp"
#include "util/clock.hpp"

#include <SQLiteCpp/SQLiteCpp.h>
#include <sqlite3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "scan_folder.hpp"

namespace phenorig::store {
namespace {

// Migration k takes the schema from version k to k + 1. Append only; never edit a shipped one.
const std::vector<const char*> kMigrations = {
    R"sql(
    CREATE TABLE plants (
      id TEXT PRIMARY KEY, barcode TEXT UNIQUE, genotype TEXT, treatment TEXT, pot TEXT,
      sowing_date TEXT, stage TEXT);
    CREATE TABLE scans (
      id INTEGER PRIMARY KEY AUTOINCREMENT, plant_id TEXT NOT NULL REFERENCES plants(id),
      stage TEXT, folder TEXT, state TEXT NOT NULL, reason TEXT,
      images_planned INTEGER, images_taken INTEGER, created_utc TEXT, updated_utc TEXT);
    CREATE INDEX scans_plant ON scans(plant_id);
    CREATE TABLE jobs (
      id INTEGER PRIMARY KEY AUTOINCREMENT, kind TEXT NOT NULL, scan_id INTEGER REFERENCES scans(id),
      state TEXT NOT NULL, attempts INTEGER NOT NULL DEFAULT 0, error TEXT,
      created_utc TEXT, updated_utc TEXT);
    CREATE TABLE traits (
      scan_id INTEGER NOT NULL REFERENCES scans(id), name TEXT NOT NULL, value REAL, unit TEXT,
      PRIMARY KEY (scan_id, name));
    )sql",
    R"sql(
    CREATE TABLE schedules (
      id INTEGER PRIMARY KEY AUTOINCREMENT, name TEXT, plants TEXT NOT NULL, weekday INTEGER,
      minute_of_day INTEGER, once_local TEXT, checked_utc TEXT, created_utc TEXT);
    )sql",
    // v3: plant groups; a schedule names plants, groups, or both.
    R"sql(
    ALTER TABLE plants ADD COLUMN plant_group TEXT NOT NULL DEFAULT '';
    ALTER TABLE schedules ADD COLUMN plant_groups TEXT NOT NULL DEFAULT '';
    CREATE INDEX plants_by_group ON plants(plant_group);
    )sql",
    // v4: a job carries its specification (what it runs, as JSON), where it was submitted (the
    // backend and its id for the job) and the backend's last word on it.
    R"sql(
    ALTER TABLE jobs ADD COLUMN spec TEXT NOT NULL DEFAULT '';
    ALTER TABLE jobs ADD COLUMN backend TEXT NOT NULL DEFAULT '';
    ALTER TABLE jobs ADD COLUMN backend_id TEXT NOT NULL DEFAULT '';
    ALTER TABLE jobs ADD COLUMN reason TEXT NOT NULL DEFAULT '';
    )sql",
    // v5: traits keep their provenance. Each measurement of a scan (one job's traits) is kept
    // beside earlier ones with the program version and the job's specification; `traits`
    // becomes a view of each scan's latest measurement, so readers of the old table go on.
    R"sql(
    CREATE TABLE measurements (
      id INTEGER PRIMARY KEY AUTOINCREMENT, scan_id INTEGER NOT NULL REFERENCES scans(id),
      job_id INTEGER UNIQUE REFERENCES jobs(id), program_version TEXT NOT NULL DEFAULT '',
      options TEXT NOT NULL DEFAULT '', created_utc TEXT);
    CREATE INDEX measurements_scan ON measurements(scan_id);
    INSERT INTO measurements (scan_id, options, created_utc)
      SELECT DISTINCT scan_id, 'stored before measurements kept their provenance', '' FROM traits;
    CREATE TABLE trait_values (
      measurement_id INTEGER NOT NULL REFERENCES measurements(id), name TEXT NOT NULL, value REAL, unit TEXT,
      PRIMARY KEY (measurement_id, name));
    INSERT INTO trait_values SELECT m.id, t.name, t.value, t.unit FROM traits t JOIN measurements m ON m.scan_id = t.scan_id;
    DROP TABLE traits;
    CREATE VIEW traits AS
      SELECT m.scan_id, v.name, v.value, v.unit, m.id AS measurement_id FROM trait_values v
      JOIN measurements m ON m.id = v.measurement_id
      WHERE m.id = (SELECT max(l.id) FROM measurements l WHERE l.scan_id = m.scan_id);
    -- A scheduled scan nobody served in time is marked missed (it was known by its reason's words).
    ALTER TABLE scans ADD COLUMN missed INTEGER NOT NULL DEFAULT 0;
    UPDATE scans SET missed = 1 WHERE state = 'failed' AND reason LIKE 'missed%';
    )sql",
    // v6: organ-level traits, one row per organ and trait of a measurement.
    R"sql(
    CREATE TABLE organ_values (
      measurement_id INTEGER NOT NULL REFERENCES measurements(id), instance INTEGER NOT NULL, organ TEXT NOT NULL,
      name TEXT NOT NULL, value REAL, unit TEXT, PRIMARY KEY (measurement_id, instance, name));
    )sql",
    // v7: the climate log (the controller's air sensor, imported weather loggers).
    R"sql(
    CREATE TABLE climate_samples (
      id INTEGER PRIMARY KEY AUTOINCREMENT, time_utc TEXT NOT NULL, temperature_c REAL, humidity_pct REAL,
      status TEXT NOT NULL, source TEXT NOT NULL);
    CREATE INDEX climate_time ON climate_samples(time_utc);
    )sql",
    // v8: each trait value carries its uncertainty (one standard deviation, in its unit) and
    // where that came from (the rig's repeatability, a bootstrap); a measurement names the camera
    // calibration its scan was reconstructed with.
    R"sql(
    ALTER TABLE trait_values ADD COLUMN uncertainty REAL;
    ALTER TABLE trait_values ADD COLUMN uncertainty_source TEXT NOT NULL DEFAULT '';
    ALTER TABLE measurements ADD COLUMN calibration TEXT NOT NULL DEFAULT '';
    )sql",
    // v9: a plant may name its species (a mixed trial); empty: the rig file's.
    R"sql(
    ALTER TABLE plants ADD COLUMN species TEXT NOT NULL DEFAULT '';
    )sql",
    // v10: when a scan's turn began: its traits are of that moment, not of the schedule's slot
    // that made it wait for the plant (empty until it turns; older scans: their creation).
    R"sql(
    ALTER TABLE scans ADD COLUMN acquired_utc TEXT NOT NULL DEFAULT '';
    )sql",
    // v11: each organ value carries its uncertainty too (one standard deviation, in its unit; a
    // bootstrap of the organ step, its leaves matched draw by draw) and where it came from.
    R"sql(
    ALTER TABLE organ_values ADD COLUMN uncertainty REAL;
    ALTER TABLE organ_values ADD COLUMN uncertainty_source TEXT NOT NULL DEFAULT '';
    )sql",
};

constexpr const char* kJobColumns = "id, kind, scan_id, state, attempts, error, spec, backend, backend_id, reason";

const std::array<const char*, 8> kScanStates = {"queued", "waiting", "homing", "acquiring", "verifying", "stored", "failed", "cancelled"};
const std::array<const char*, 4> kJobStates = {"queued", "running", "done", "failed"};

template <class F>
auto Guard(const std::string& what, F&& f) -> Result<decltype(f())> {
  try {
    if constexpr (std::is_void_v<decltype(f())>) {
      f();
      return {};
    } else {
      return f();
    }
  } catch (const SQLite::Exception& e) {
    return Fail(ErrorCode::kIo, what + ": " + e.what());
  }
}

std::string Text(const SQLite::Column& c) { return c.isNull() ? "" : c.getString(); }

ScanRecord ReadScan(SQLite::Statement& q) {
  ScanRecord s;
  s.id = q.getColumn(0).getInt64();
  s.plant_id = Text(q.getColumn(1));
  s.stage = Text(q.getColumn(2));
  s.folder = Text(q.getColumn(3));
  s.state = ParseScanState(Text(q.getColumn(4))).value_or(ScanState::kFailed);
  s.reason = Text(q.getColumn(5));
  s.images_planned = q.getColumn(6).getInt();
  s.images_taken = q.getColumn(7).getInt();
  s.missed = q.getColumn(10).getInt() != 0;
  s.created_utc = Text(q.getColumn(8));
  s.updated_utc = Text(q.getColumn(9));
  s.acquired_utc = Text(q.getColumn(11));
  return s;
}

Job ReadJob(SQLite::Statement& q) {
  Job j;
  j.id = q.getColumn(0).getInt64();
  j.kind = Text(q.getColumn(1));
  j.scan_id = q.getColumn(2).getInt64();
  const std::string state = Text(q.getColumn(3));
  for (size_t k = 0; k < kJobStates.size(); ++k)
    if (state == kJobStates[k]) j.state = static_cast<JobState>(k);
  j.attempts = q.getColumn(4).getInt();
  j.error = Text(q.getColumn(5));
  j.spec = Text(q.getColumn(6));
  j.backend = Text(q.getColumn(7));
  j.backend_id = Text(q.getColumn(8));
  j.reason = Text(q.getColumn(9));
  return j;
}

constexpr const char* kPlantColumns = "id, barcode, genotype, treatment, pot, sowing_date, stage, plant_group, species";

Plant ReadPlant(SQLite::Statement& q) {
  return {Text(q.getColumn(0)), Text(q.getColumn(1)), Text(q.getColumn(2)), Text(q.getColumn(3)), Text(q.getColumn(4)),
          Text(q.getColumn(5)), Text(q.getColumn(6)), Text(q.getColumn(7)), Text(q.getColumn(8))};
}

// A plant without a barcode is found by its id.
// Binds a plant's fields as ?1 .. ?9 in kPlantColumns' order (an absent barcode is the id).
void BindPlant(SQLite::Statement& q, const Plant& p) {
  q.bind(1, p.id);
  q.bind(2, p.barcode.empty() ? p.id : p.barcode);
  q.bind(3, p.genotype);
  q.bind(4, p.treatment);
  q.bind(5, p.pot);
  q.bind(6, p.sowing_date);
  q.bind(7, p.stage);
  q.bind(8, p.group);
  q.bind(9, p.species);
}

void InsertPlant(SQLite::Database& db, const Plant& p) {
  SQLite::Statement q(db, std::string("INSERT INTO plants (") + kPlantColumns + ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
  BindPlant(q, p);
  q.exec();
}

constexpr const char* kScanColumns =
    "id, plant_id, stage, folder, state, reason, images_planned, images_taken, created_utc, updated_utc, missed, acquired_utc";

}  // namespace

const char* ScanStateName(ScanState s) { return kScanStates[static_cast<size_t>(s)]; }
const char* JobStateName(JobState s) { return kJobStates[static_cast<size_t>(s)]; }
std::optional<ScanState> ParseScanState(const std::string& name) {
  for (size_t k = 0; k < kScanStates.size(); ++k)
    if (name == kScanStates[k]) return static_cast<ScanState>(k);
  return std::nullopt;
}
bool IsFinal(ScanState s) { return s == ScanState::kStored || s == ScanState::kFailed || s == ScanState::kCancelled; }

Database::Database(std::unique_ptr<SQLite::Database> db, std::string path) : db_(std::move(db)), path_(std::move(path)) {}

template <class F>
auto Database::Locked(const std::string& what, F&& f) -> decltype(auto) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  return Guard(what, std::forward<F>(f));
}
Database::~Database() = default;

int Database::LatestSchemaVersion() { return static_cast<int>(kMigrations.size()); }

int Database::schema_version() const {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  return db_->execAndGet("PRAGMA user_version").getInt();
}

Result<std::unique_ptr<Database>> Database::Open(const std::string& path) {
  auto db = Guard(path, [&] {
    auto d = std::make_unique<SQLite::Database>(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    d->exec("PRAGMA journal_mode = WAL");
    d->exec("PRAGMA foreign_keys = ON");
    d->exec("PRAGMA synchronous = FULL");  // a stored scan must survive a power cut
    d->setBusyTimeout(5000);
    return d;
  });
  if (!db) return tl::unexpected(db.error());
  std::unique_ptr<Database> out(new Database(std::move(*db), path));
  if (auto ok = out->Migrate(); !ok) return tl::unexpected(ok.error());
  return out;
}

Result<void> Database::Migrate() {
  return Locked(path_, [&]() -> void {
    const int version = schema_version();
    if (version > LatestSchemaVersion())
      throw SQLite::Exception("schema version " + std::to_string(version) + " is newer than this phenorig's " +
                              std::to_string(LatestSchemaVersion()) + ": upgrade phenorig");
    for (int v = version; v < LatestSchemaVersion(); ++v) {
      SQLite::Transaction t(*db_);
      db_->exec(kMigrations[v]);
      db_->exec("PRAGMA user_version = " + std::to_string(v + 1));
      t.commit();
    }
  });
}

Result<void> Database::AddPlant(const Plant& p) {
  if (auto ok = CheckPlant(p); !ok) return ok;
  auto existing = FindPlant(p.id);
  if (!existing) return tl::unexpected(existing.error());
  if (*existing) return Fail(ErrorCode::kInvalidArgument, "plant " + p.id + " is already registered");
  return Locked(path_ + ": adding plant " + p.id, [&] {
    InsertPlant(*db_, p);
  });
}

Result<void> Database::UpdatePlant(const Plant& p) {
  if (auto ok = CheckPlant(p); !ok) return ok;
  auto existing = FindPlant(p.id);
  if (!existing) return tl::unexpected(existing.error());
  if (!*existing || (*existing)->id != p.id) return Fail(ErrorCode::kNotFound, "no plant " + p.id + " is registered");
  const std::string barcode = p.barcode.empty() ? p.id : p.barcode;
  auto holder = FindPlant(barcode);
  if (!holder) return tl::unexpected(holder.error());
  if (*holder && (*holder)->id != p.id)
    return Fail(ErrorCode::kInvalidArgument, "barcode " + barcode + " is already plant " + (*holder)->id + "'s");
  return Locked(path_ + ": updating plant " + p.id, [&] {
    SQLite::Statement q(*db_, "UPDATE plants SET barcode = ?2, genotype = ?3, treatment = ?4, pot = ?5, "
                              "sowing_date = ?6, stage = ?7, plant_group = ?8, species = ?9 WHERE id = ?1");
    BindPlant(q, p);
    q.exec();
  });
}

Result<std::optional<Plant>> Database::FindPlant(const std::string& key) {
  return Locked(path_, [&]() -> std::optional<Plant> {
    SQLite::Statement q(*db_, std::string("SELECT ") + kPlantColumns + " FROM plants WHERE id = ? OR barcode = ?");
    q.bind(1, key);
    q.bind(2, key);
    if (!q.executeStep()) return std::nullopt;
    return ReadPlant(q);
  });
}

Result<std::vector<Plant>> Database::ListPlants() {
  return Locked(path_, [&] {
    std::vector<Plant> out;
    SQLite::Statement q(*db_, std::string("SELECT ") + kPlantColumns + " FROM plants ORDER BY id");
    while (q.executeStep()) out.push_back(ReadPlant(q));
    return out;
  });
}

Result<void> Database::SetPlantStage(const std::string& id, const std::string& stage) {
  return Locked(path_, [&]() -> void {
    SQLite::Statement q(*db_, "UPDATE plants SET stage = ? WHERE id = ?");
    q.bind(1, stage);
    q.bind(2, id);
    if (q.exec() == 0) throw SQLite::Exception("no plant " + id);
  });
}

Result<int> Database::ImportPlantsCsv(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return Fail(ErrorCode::kIo, path + ": cannot read (" + ec.message() + ")");
  if (size > kMaxImportBytes)
    return Fail(ErrorCode::kInvalidArgument, path + ": " + std::to_string(size) + " bytes is more than an import takes (" +
                                                 std::to_string(kMaxImportBytes >> 20) + " MiB); split it");
  std::ifstream in(path, std::ios::binary);
  std::string text(size, '\0');
  if (!in.read(text.data(), static_cast<std::streamsize>(size))) return Fail(ErrorCode::kIo, path + ": cannot read");
  auto plants = ParsePlantsCsv(path, text);
  if (!plants) return tl::unexpected(plants.error());
  return ImportPlants(*plants, path);
}

Result<int> Database::ImportPlants(const std::vector<Plant>& plants, const std::string& path) {
  for (const Plant& p : plants)
    if (auto ok = CheckPlant(p); !ok) return Fail(ErrorCode::kInvalidArgument, path + ": " + ok.error().message);
  // All or nothing: a plant already registered (a constraint) names the plant; anything else is the store's.
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  const Plant* inserting = nullptr;
  try {
    SQLite::Transaction t(*db_);
    for (const Plant& p : plants) {
      inserting = &p;
      InsertPlant(*db_, p);
    }
    t.commit();
  } catch (const SQLite::Exception& e) {
    if (inserting && e.getErrorCode() == SQLITE_CONSTRAINT)
      return Fail(ErrorCode::kInvalidArgument, path + ": plant " + inserting->id + ": already registered (or its barcode is): nothing imported");
    return Fail(ErrorCode::kIo, path_ + ": importing " + path + ": " + e.what());
  }
  return static_cast<int>(plants.size());
}

Result<int64_t> Database::CreateScan(const std::string& plant_id, const std::string& stage, const std::string& folder,
                                     int images_planned, ScanState initial, const std::string& reason) {
  return Locked(path_ + ": creating a scan of " + plant_id, [&] {
    SQLite::Statement q(*db_, "INSERT INTO scans (plant_id, stage, folder, state, reason, images_planned, images_taken, "
                              "created_utc, updated_utc) VALUES (?, ?, ?, ?, ?, ?, 0, ?, ?)");
    const std::string now = UtcNowIso();
    q.bind(1, plant_id);
    q.bind(2, stage);
    q.bind(3, folder);
    q.bind(4, ScanStateName(initial));
    q.bind(5, reason);
    q.bind(6, images_planned);
    q.bind(7, now);
    q.bind(8, now);
    q.exec();
    return db_->getLastInsertRowid();
  });
}

Result<void> Database::SetScanState(int64_t id, ScanState state, const std::string& reason, int images_taken) {
  return Locked(path_ + ": scan " + std::to_string(id), [&]() -> void {
    // The first turn's start is the scan's moment (a rescan after a failed turn keeps it).
    SQLite::Statement q(*db_, "UPDATE scans SET state = ?1, reason = ?2, images_taken = CASE WHEN ?3 >= 0 THEN ?3 ELSE images_taken "
                              "END, updated_utc = ?4, acquired_utc = CASE WHEN ?1 = 'acquiring' AND acquired_utc = '' THEN ?4 "
                              "ELSE acquired_utc END WHERE id = ?5");
    q.bind(1, ScanStateName(state));
    q.bind(2, reason);
    q.bind(3, images_taken);
    q.bind(4, UtcNowIso());
    q.bind(5, static_cast<int64_t>(id));
    if (q.exec() == 0) throw SQLite::Exception("no such scan");
  });
}

Result<void> Database::MarkScanMissed(int64_t id, const std::string& reason) {
  return Locked(path_ + ": scan " + std::to_string(id), [&]() -> void {
    SQLite::Statement q(*db_, "UPDATE scans SET state = 'failed', missed = 1, reason = ?, updated_utc = ? WHERE id = ?");
    q.bind(1, reason);
    q.bind(2, UtcNowIso());
    q.bind(3, static_cast<int64_t>(id));
    if (q.exec() == 0) throw SQLite::Exception("no such scan");
  });
}

Result<void> Database::SetScanFolder(int64_t id, const std::string& folder) {
  return Locked(path_ + ": scan " + std::to_string(id), [&]() -> void {
    SQLite::Statement q(*db_, "UPDATE scans SET folder = ? WHERE id = ?");
    q.bind(1, folder);
    q.bind(2, static_cast<int64_t>(id));
    q.exec();
  });
}

Result<std::optional<ScanRecord>> Database::GetScan(int64_t id) {
  return Locked(path_, [&]() -> std::optional<ScanRecord> {
    SQLite::Statement q(*db_, std::string("SELECT ") + kScanColumns + " FROM scans WHERE id = ?");
    q.bind(1, static_cast<int64_t>(id));
    if (!q.executeStep()) return std::nullopt;
    return ReadScan(q);
  });
}

Result<std::vector<ScanRecord>> Database::ListScans(const std::string& plant_id) {
  return Locked(path_, [&] {
    SQLite::Statement q(*db_, std::string("SELECT ") + kScanColumns + " FROM scans WHERE ? = '' OR plant_id = ? ORDER BY id");
    q.bind(1, plant_id);
    q.bind(2, plant_id);
    std::vector<ScanRecord> out;
    while (q.executeStep()) out.push_back(ReadScan(q));
    return out;
  });
}

Result<int> Database::FailInterruptedScans(const std::string& reason) {
  return Locked(path_, [&] {
    SQLite::Statement q(*db_, "UPDATE scans SET state = 'failed', reason = ?, updated_utc = ? WHERE state IN "
                              "('homing', 'acquiring', 'verifying')");
    q.bind(1, reason);
    q.bind(2, UtcNowIso());
    return q.exec();
  });
}

Result<int64_t> Database::EnqueueJob(const std::string& kind, int64_t scan_id, const std::string& spec,
                                     const std::string& backend) {
  return Locked(path_ + ": queueing a " + kind + " job", [&] {
    SQLite::Statement q(*db_, "INSERT INTO jobs (kind, scan_id, state, spec, backend, created_utc, updated_utc) "
                              "VALUES (?, ?, 'queued', ?, ?, ?, ?)");
    const std::string now = UtcNowIso();
    q.bind(1, kind);
    q.bind(2, static_cast<int64_t>(scan_id));
    q.bind(3, spec);
    q.bind(4, backend);
    q.bind(5, now);
    q.bind(6, now);
    q.exec();
    return db_->getLastInsertRowid();
  });
}

Result<std::optional<Job>> Database::ClaimJob(const std::optional<std::vector<std::string>>& backends) {
  return Locked(path_, [&]() -> std::optional<Job> {
    SQLite::Transaction t(*db_, SQLite::TransactionBehavior::IMMEDIATE);
    std::string where = "state = 'queued'";
    if (backends) {
      where += " AND backend IN (";
      for (size_t i = 0; i < backends->size(); ++i) where += i == 0 ? "?" : ", ?";
      where += ")";
    }
    SQLite::Statement q(*db_, std::string("SELECT ") + kJobColumns + " FROM jobs WHERE " + where + " ORDER BY id LIMIT 1");
    if (backends)
      for (size_t i = 0; i < backends->size(); ++i) q.bind(static_cast<int>(i + 1), (*backends)[i]);
    if (!q.executeStep()) return std::nullopt;
    Job j = ReadJob(q);
    q.reset();
    SQLite::Statement u(*db_, "UPDATE jobs SET state = 'running', attempts = attempts + 1, updated_utc = ? WHERE id = ?");
    u.bind(1, UtcNowIso());
    u.bind(2, static_cast<int64_t>(j.id));
    u.exec();
    t.commit();
    j.state = JobState::kRunning;
    ++j.attempts;
    return j;
  });
}

Result<void> Database::FinishJob(int64_t id, bool ok, const std::string& error) {
  return Locked(path_ + ": job " + std::to_string(id), [&]() -> void {
    SQLite::Statement q(*db_, "UPDATE jobs SET state = ?, error = ?, updated_utc = ? WHERE id = ? AND state = 'running'");
    q.bind(1, ok ? "done" : "failed");
    q.bind(2, error);
    q.bind(3, UtcNowIso());
    q.bind(4, static_cast<int64_t>(id));
    if (q.exec() == 0) throw SQLite::Exception("not running (finished twice?)");
  });
}

Result<std::vector<Job>> Database::ListJobs() {
  return Locked(path_, [&] {
    SQLite::Statement q(*db_, std::string("SELECT ") + kJobColumns + " FROM jobs ORDER BY id");
    std::vector<Job> out;
    while (q.executeStep()) out.push_back(ReadJob(q));
    return out;
  });
}

Result<int> Database::RequeueInterruptedJobs(const std::string& reattaching_backend) {
  return Locked(path_, [&] {
    SQLite::Statement q(*db_, "UPDATE jobs SET state = 'queued', backend_id = '', reason = 'the daemon stopped while it ran' "
                              "WHERE state = 'running' AND (backend = '' OR backend != ? OR backend_id = '')");
    q.bind(1, reattaching_backend);
    return q.exec();
  });
}

Result<void> Database::SetJobSpec(int64_t id, const std::string& spec) {
  return Locked(path_ + ": job " + std::to_string(id), [&] {
    SQLite::Statement q(*db_, "UPDATE jobs SET spec = ?, updated_utc = ? WHERE id = ?");
    q.bind(1, spec);
    q.bind(2, UtcNowIso());
    q.bind(3, static_cast<int64_t>(id));
    q.exec();
  });
}

Result<void> Database::SetJobSubmitted(int64_t id, const std::string& backend, const std::string& backend_id) {
  return Locked(path_ + ": job " + std::to_string(id), [&] {
    SQLite::Statement q(*db_, "UPDATE jobs SET backend = ?, backend_id = ?, reason = '', updated_utc = ? WHERE id = ?");
    q.bind(1, backend);
    q.bind(2, backend_id);
    q.bind(3, UtcNowIso());
    q.bind(4, static_cast<int64_t>(id));
    q.exec();
  });
}

Result<void> Database::SetJobReason(int64_t id, const std::string& reason) {
  return Locked(path_ + ": job " + std::to_string(id), [&] {
    SQLite::Statement q(*db_, "UPDATE jobs SET reason = ?, updated_utc = ? WHERE id = ?");
    q.bind(1, reason);
    q.bind(2, UtcNowIso());
    q.bind(3, static_cast<int64_t>(id));
    q.exec();
  });
}

Result<void> Database::RequeueJob(int64_t id, const std::string& reason) {
  return Locked(path_ + ": job " + std::to_string(id), [&]() -> void {
    SQLite::Statement q(*db_, "UPDATE jobs SET state = 'queued', backend_id = '', reason = ?, updated_utc = ? "
                              "WHERE id = ? AND state = 'running'");
    q.bind(1, reason);
    q.bind(2, UtcNowIso());
    q.bind(3, static_cast<int64_t>(id));
    if (q.exec() == 0) throw SQLite::Exception("not running");
  });
}

Result<int64_t> Database::StoreTraits(int64_t scan_id, const Provenance& provenance,
                                      const std::vector<std::pair<std::string, std::pair<double, std::string>>>& traits,
                                      const std::vector<OrganValue>& organs,
                                      const std::map<std::string, TraitUncertainty>& uncertainty) {
  return Locked(path_ + ": traits of scan " + std::to_string(scan_id), [&]() -> int64_t {
    SQLite::Transaction t(*db_);
    if (provenance.job_id != 0) {
      SQLite::Statement seen(*db_, "SELECT id FROM measurements WHERE job_id = ?");
      seen.bind(1, static_cast<int64_t>(provenance.job_id));
      if (seen.executeStep()) return seen.getColumn(0).getInt64();  // stored once per job
    }
    SQLite::Statement m(*db_, "INSERT INTO measurements (scan_id, job_id, program_version, options, created_utc, calibration) "
                              "VALUES (?, ?, ?, ?, ?, ?)");
    m.bind(1, static_cast<int64_t>(scan_id));
    if (provenance.job_id != 0) m.bind(2, static_cast<int64_t>(provenance.job_id));
    m.bind(3, provenance.program_version);
    m.bind(4, provenance.options);
    m.bind(5, UtcNowIso());
    m.bind(6, provenance.calibration);
    m.exec();
    const int64_t id = db_->getLastInsertRowid();
    for (const auto& [name, vu] : traits) {
      SQLite::Statement q(*db_, "INSERT INTO trait_values (measurement_id, name, value, unit, uncertainty, uncertainty_source) "
                                "VALUES (?, ?, ?, ?, ?, ?)");
      q.bind(1, static_cast<int64_t>(id));
      q.bind(2, name);
      q.bind(3, vu.first);
      q.bind(4, vu.second);
      if (const auto u = uncertainty.find(name); u != uncertainty.end() && std::isfinite(u->second.sd)) {
        q.bind(5, u->second.sd);
        q.bind(6, u->second.source);
      } else {
        q.bind(5);
        q.bind(6, "");
      }
      q.exec();
    }
    for (const OrganValue& o : organs) {
      SQLite::Statement q(*db_, "INSERT INTO organ_values VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
      q.bind(1, static_cast<int64_t>(id));
      q.bind(2, o.instance);
      q.bind(3, o.organ);
      q.bind(4, o.name);
      q.bind(5, o.value);
      q.bind(6, o.unit);
      if (o.uncertainty && std::isfinite(*o.uncertainty)) q.bind(7, *o.uncertainty), q.bind(8, o.uncertainty_source);
      else q.bind(7), q.bind(8, "");
      q.exec();
    }
    t.commit();
    return id;
  });
}

Result<std::vector<Measurement>> Database::ListMeasurements(int64_t scan_id) {
  return Locked(path_, [&] {
    SQLite::Statement q(*db_, "SELECT id, scan_id, job_id, program_version, options, created_utc, calibration FROM measurements "
                              "WHERE scan_id = ? ORDER BY id");
    q.bind(1, static_cast<int64_t>(scan_id));
    std::vector<Measurement> out;
    while (q.executeStep())
      out.push_back({q.getColumn(0).getInt64(), q.getColumn(1).getInt64(), q.getColumn(2).isNull() ? 0 : q.getColumn(2).getInt64(),
                     Text(q.getColumn(3)), Text(q.getColumn(4)), Text(q.getColumn(5)), Text(q.getColumn(6))});
    return out;
  });
}

namespace {

// The scans a TraitFilter picks, joined to a query's measurements m (BindFilter binds ?1 to ?5).
// A scan's moment: when its turn began, else (a scan from before v10) when it was made.
const std::string kScanTime = "(CASE WHEN s.acquired_utc <> '' THEN s.acquired_utc ELSE s.created_utc END)";
const std::string kFilteredScans =
    "JOIN scans s ON s.id = m.scan_id JOIN plants p ON p.id = s.plant_id "
    "WHERE (?1 = '' OR s.plant_id = ?1) AND (?2 = '' OR p.genotype = ?2) "
    "AND (?3 = '' OR " + kScanTime + " >= ?3) AND (?4 = '' OR " + kScanTime + " <= ?4) "
    "AND (?5 OR m.id = (SELECT max(l.id) FROM measurements l WHERE l.scan_id = m.scan_id)) ";

void BindFilter(SQLite::Statement& q, const TraitFilter& f) {
  q.bind(1, f.plant_id);
  q.bind(2, f.genotype);
  q.bind(3, f.from_utc);
  q.bind(4, f.to_utc);
  q.bind(5, f.every_measurement ? 1 : 0);
}

}  // namespace

Result<std::vector<TraitRow>> Database::QueryTraits(const TraitFilter& f) {
  return Locked(path_, [&] {
    SQLite::Statement q(*db_, "SELECT m.scan_id, s.plant_id, p.genotype, " + kScanTime + ", v.name, v.value, v.unit, m.id, "
                                          "v.uncertainty, v.uncertainty_source "
                                          "FROM trait_values v JOIN measurements m ON m.id = v.measurement_id " +
                                  kFilteredScans + "ORDER BY s.plant_id, " + kScanTime + ", m.id, v.name");
    BindFilter(q, f);
    std::vector<TraitRow> out;
    while (q.executeStep()) {
      out.push_back({q.getColumn(0).getInt64(), Text(q.getColumn(1)), Text(q.getColumn(2)), Text(q.getColumn(3)),
                     Text(q.getColumn(4)), q.getColumn(5).getDouble(), Text(q.getColumn(6)), q.getColumn(7).getInt64()});
      if (!q.getColumn(8).isNull()) out.back().uncertainty = {q.getColumn(8).getDouble(), Text(q.getColumn(9))};
    }
    return out;
  });
}

Result<void> Database::AddClimateSamples(const std::vector<ClimateSample>& samples) {
  return Locked(path_ + ": storing " + std::to_string(samples.size()) + " climate sample(s)", [&] {
    SQLite::Transaction t(*db_);
    SQLite::Statement q(*db_, "INSERT INTO climate_samples (time_utc, temperature_c, humidity_pct, status, source) VALUES (?, ?, ?, ?, ?)");
    for (const ClimateSample& c : samples) {
      q.bind(1, c.time_utc);
      if (c.temperature_c) q.bind(2, *c.temperature_c);
      else q.bind(2);
      if (c.humidity_pct) q.bind(3, *c.humidity_pct);
      else q.bind(3);
      q.bind(4, c.status);
      q.bind(5, c.source);
      q.exec();
      q.reset();
    }
    t.commit();
  });
}

Result<std::vector<ClimateSample>> Database::QueryClimate(const std::string& from, const std::string& to) {
  return Locked(path_, [&] {
    SQLite::Statement q(*db_, "SELECT time_utc, temperature_c, humidity_pct, status, source FROM climate_samples "
                              "WHERE (? = '' OR time_utc >= ?) AND (? = '' OR time_utc < ?) ORDER BY time_utc, id");
    q.bind(1, from);
    q.bind(2, from);
    q.bind(3, to);
    q.bind(4, to);
    std::vector<ClimateSample> out;
    while (q.executeStep()) {
      ClimateSample c;
      c.time_utc = Text(q.getColumn(0));
      if (!q.getColumn(1).isNull()) c.temperature_c = q.getColumn(1).getDouble();
      if (!q.getColumn(2).isNull()) c.humidity_pct = q.getColumn(2).getDouble();
      c.status = Text(q.getColumn(3));
      c.source = Text(q.getColumn(4));
      out.push_back(std::move(c));
    }
    return out;
  });
}

Result<std::vector<OrganRow>> Database::QueryOrgans(const TraitFilter& f) {
  return Locked(path_, [&] {
    SQLite::Statement q(*db_, "SELECT m.scan_id, s.plant_id, p.genotype, " + kScanTime + ", o.instance, o.organ, o.name, "
                                          "o.value, o.unit, m.id, o.uncertainty, o.uncertainty_source FROM organ_values o "
                                          "JOIN measurements m ON m.id = o.measurement_id " +
                                  kFilteredScans + "ORDER BY s.plant_id, " + kScanTime + ", m.id, o.organ, o.instance, o.name");
    BindFilter(q, f);
    std::vector<OrganRow> out;
    while (q.executeStep()) {
      const std::optional<double> sd = q.getColumn(10).isNull() ? std::nullopt : std::optional<double>(q.getColumn(10).getDouble());
      out.push_back({q.getColumn(0).getInt64(), Text(q.getColumn(1)), Text(q.getColumn(2)), Text(q.getColumn(3)),
                     {q.getColumn(4).getInt(), Text(q.getColumn(5)), Text(q.getColumn(6)), q.getColumn(7).getDouble(), Text(q.getColumn(8)), sd,
                      Text(q.getColumn(11))},
                     q.getColumn(9).getInt64()});
    }
    return out;
  });
}

namespace {
std::string Join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : ",") + x;
  return out;
}
std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string x; std::getline(in, x, ',');)
    if (!x.empty()) out.push_back(x);
  return out;
}
}  // namespace

Result<std::vector<std::string>> Database::PlantsInGroup(const std::string& group) {
  return Locked(path_, [&] {
    SQLite::Statement q(*db_, "SELECT id FROM plants WHERE plant_group = ? ORDER BY id");
    q.bind(1, group);
    std::vector<std::string> out;
    while (q.executeStep()) out.push_back(q.getColumn(0).getString());
    return out;
  });
}

Result<std::vector<std::string>> Database::ScheduledPlants(const sched::Schedule& s) {
  std::vector<std::string> out = s.plants;
  for (const auto& g : s.groups) {
    auto members = PlantsInGroup(g);
    if (!members) return tl::unexpected(members.error());
    for (const auto& m : *members)
      if (std::find(out.begin(), out.end(), m) == out.end()) out.push_back(m);
  }
  return out;
}

Result<int64_t> Database::AddSchedule(const sched::Schedule& s) {
  const std::time_t now_t = Now();
  if (auto ok = sched::Check(s, now_t); !ok) return tl::unexpected(ok.error());
  for (const auto& p : s.plants) {
    auto plant = FindPlant(p);
    if (!plant) return tl::unexpected(plant.error());
    if (!*plant) return Fail(ErrorCode::kInvalidArgument, "unknown plant " + p + " in the schedule");  // a bad request, not a missing resource
  }
  // An empty group is almost always a typo; a group may grow after the schedule is made.
  for (const auto& g : s.groups) {
    auto members = PlantsInGroup(g);
    if (!members) return tl::unexpected(members.error());
    if (members->empty()) return Fail(ErrorCode::kInvalidArgument, "no plant is in group '" + g + "' (set it with `phenorig plants add --group`)");
  }
  return Locked(path_ + ": adding a schedule", [&] {
    SQLite::Statement q(*db_, "INSERT INTO schedules (name, plants, weekday, minute_of_day, once_local, checked_utc, created_utc, "
                              "plant_groups) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
    const std::string now = sched::UtcIso(now_t);
    q.bind(1, s.name);
    q.bind(2, Join(s.plants));
    q.bind(3, s.weekday);
    q.bind(4, s.minute_of_day);
    q.bind(5, s.once_local);
    // Slots are due in (checked, now]. Counting from a minute back, a slot a client asked for "now"
    // still comes though its request crossed into a later second; Check refuses older one-offs.
    q.bind(6, s.checked_utc.empty() ? sched::UtcIso(now_t - 60) : s.checked_utc);
    q.bind(7, now);
    q.bind(8, Join(s.groups));
    q.exec();
    return db_->getLastInsertRowid();
  });
}

Result<std::vector<sched::Schedule>> Database::ListSchedules() {
  return Locked(path_, [&] {
    SQLite::Statement q(*db_, "SELECT id, name, plants, weekday, minute_of_day, once_local, checked_utc, plant_groups FROM schedules "
                              "ORDER BY id");
    std::vector<sched::Schedule> out;
    while (q.executeStep()) {
      sched::Schedule s;
      s.id = q.getColumn(0).getInt64();
      s.name = Text(q.getColumn(1));
      s.plants = Split(Text(q.getColumn(2)));
      s.weekday = q.getColumn(3).getInt();
      s.minute_of_day = q.getColumn(4).getInt();
      s.once_local = Text(q.getColumn(5));
      s.checked_utc = Text(q.getColumn(6));
      s.groups = Split(Text(q.getColumn(7)));
      out.push_back(s);
    }
    return out;
  });
}

Result<void> Database::DeleteSchedule(int64_t id) {
  return Locked(path_, [&]() -> void {
    SQLite::Statement q(*db_, "DELETE FROM schedules WHERE id = ?");
    q.bind(1, static_cast<int64_t>(id));
    if (q.exec() == 0) throw SQLite::Exception("no schedule " + std::to_string(id));
  });
}

Result<void> Database::SetScheduleChecked(int64_t id, const std::string& utc) {
  return Locked(path_, [&]() -> void {
    SQLite::Statement q(*db_, "UPDATE schedules SET checked_utc = ? WHERE id = ?");
    q.bind(1, utc);
    q.bind(2, static_cast<int64_t>(id));
    q.exec();
  });
}

}  // namespace phenorig::store
