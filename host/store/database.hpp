// The rig's database (SQLite in WAL mode, through SQLiteCpp): plants, scans, jobs and traits,
// with numbered schema migrations. Every write is one transaction, so a crash or a full disk
// leaves the database as it was before the write. Safe from any thread by construction: every
// call holds the store's lock for its whole transaction, so one thread's writes can never land
// inside, or be rolled back with, another's. Scan folders hold the frames; the database
// holds what is known about them.
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "plant_fields.hpp"
#include "sched/schedule.hpp"
#include "util/result.hpp"

namespace SQLite {
class Database;
}

namespace phenorig::store {


// A scan's life: queued -> waiting (for the plant on the table) -> homing -> acquiring ->
// verifying -> stored; or failed (with a reason) or cancelled at any point.
enum class ScanState { kQueued, kWaiting, kHoming, kAcquiring, kVerifying, kStored, kFailed, kCancelled };
const char* ScanStateName(ScanState state);
std::optional<ScanState> ParseScanState(const std::string& name);
bool IsFinal(ScanState state);

struct ScanRecord {
  int64_t id = 0;
  std::string plant_id, stage, folder;
  ScanState state = ScanState::kQueued;
  std::string reason;  // why it failed or was cancelled
  int images_planned = 0, images_taken = 0;
  std::string created_utc, updated_utc;
  std::string acquired_utc;  // when its first turn began (empty before); its traits' moment
  bool missed = false;  // failed because a scheduled slot passed unserved
};

enum class JobState { kQueued, kRunning, kDone, kFailed };
const char* JobStateName(JobState state);

struct Job {
  int64_t id = 0;
  std::string kind;  // "recon": reconstruct the scan and measure it
  int64_t scan_id = 0;
  JobState state = JobState::kQueued;
  int attempts = 0;
  std::string error;
  std::string spec;        // what it runs (jobs::JobSpec as JSON), fixed when it was queued
  std::string backend;     // where it was last submitted: "local", "slurm"
  std::string backend_id;  // the backend's id for it (a process id, a Slurm job id)
  std::string reason;      // the backend's last word on it (pending because ..., retried because ...)
};

// A trait value's uncertainty: one standard deviation in the trait's unit, and where it came
// from ("repeatability": the rig's standard error of measurement from repeated scans;
// "bootstrap": the parametric bootstrap of the scan's own cloud).
struct TraitUncertainty {
  double sd = 0;
  std::string source;
};

struct TraitRow {
  int64_t scan_id = 0;
  std::string plant_id, genotype, date_utc, name;
  double value = 0;
  std::string unit;
  int64_t measurement_id = 0;
  std::optional<TraitUncertainty> uncertainty;  // none for values stored without one
};

// Where a scan's traits came from: the job that measured them, the program that ran it and
// the job's specification (its commands with every reconstruction and trait option).
struct Provenance {
  int64_t job_id = 0;  // 0: not a job's (an import, a test)
  std::string program_version;
  std::string options;
  std::string calibration;  // the camera calibration file (and its hash) the scan was reconstructed with
};

struct Measurement {
  int64_t id = 0, scan_id = 0, job_id = 0;
  std::string program_version, options, created_utc, calibration;
};

// One trait of one organ of a scan's plant (a leaf's length, a stem's height), stored with the
// measurement it belongs to.
struct OrganValue {
  int instance = -1;     // the organ's instance id in the job's organs.json and organs.ply
  std::string organ;     // leaf, stem
  std::string name;      // the organs.json key: length_m, width_m, ...
  double value = 0;
  std::string unit;
  std::optional<double> uncertainty;  // one standard deviation, in its unit; none where unknown
  std::string uncertainty_source;     // "bootstrap" (of the organ step), or empty
};

struct OrganRow {
  int64_t scan_id = 0;
  std::string plant_id, genotype, date_utc;
  OrganValue value;
  int64_t measurement_id = 0;
};

// One reading of the air beside the plants: the controller's sensor, sampled by the daemon, or a
// weather logger's row imported.
struct ClimateSample {
  std::string time_utc;                 // YYYY-MM-DDTHH:MM:SSZ
  std::optional<double> temperature_c;  // none where the sensor gave none
  std::optional<double> humidity_pct;
  std::string status = "ok";            // ok, absent, fault, unreachable (the controller did not answer)
  std::string source = "controller";    // or the imported file's name
};

struct TraitFilter {
  std::string plant_id, genotype, from_utc, to_utc;  // empty: any
  bool every_measurement = false;                    // false: each scan's latest measurement only
};

class Database {
 public:
  // Creates the file if needed, switches to WAL, and applies the migrations it lacks. A database
  // written by a newer phenorig is refused, not downgraded.
  static Result<std::unique_ptr<Database>> Open(const std::string& path);
  ~Database();

  int schema_version() const;
  static int LatestSchemaVersion();

  // Plants.
  Result<void> AddPlant(const Plant& plant);
  // Every field of a registered plant but its id, checked as AddPlant checks them; its scans
  // and traits stay its own.
  Result<void> UpdatePlant(const Plant& plant);
  Result<std::optional<Plant>> FindPlant(const std::string& id_or_barcode);
  Result<std::vector<Plant>> ListPlants();
  Result<void> SetPlantStage(const std::string& id, const std::string& stage);
  // A CSV file as ParsePlantsCsv reads it. All rows or none: the first bad one is named by line
  // and nothing is added.
  Result<int> ImportPlantsCsv(const std::string& path);
  // Plants already parsed (an upload), all or none; `source` names them in messages.
  Result<int> ImportPlants(const std::vector<Plant>& plants, const std::string& source);

  // Scans.
  Result<int64_t> CreateScan(const std::string& plant_id, const std::string& stage, const std::string& folder,
                             int images_planned, ScanState initial = ScanState::kQueued, const std::string& reason = "");
  Result<void> SetScanState(int64_t scan_id, ScanState state, const std::string& reason = "", int images_taken = -1);
  Result<void> SetScanFolder(int64_t scan_id, const std::string& folder);
  // A scheduled scan whose slot passed unserved: failed, and marked missed.
  Result<void> MarkScanMissed(int64_t scan_id, const std::string& reason);  // relative to the data folder
  Result<std::optional<ScanRecord>> GetScan(int64_t scan_id);
  Result<std::vector<ScanRecord>> ListScans(const std::string& plant_id = "");
  // After a restart: scans the rig was working on (homing, acquiring, verifying) when the daemon
  // died are failed with this reason (their frames stay in their folders); queued and waiting
  // ones wait on. Returns how many failed.
  Result<int> FailInterruptedScans(const std::string& reason);

  // Jobs: a persisted queue. `backend` is where the job is to run ("": wherever the daemon
  // runs jobs by default). Claim marks the oldest queued job running and counts the attempt;
  // given `backends` (those with room; "" for jobs queued without one), only a job for one of them.
  Result<int64_t> EnqueueJob(const std::string& kind, int64_t scan_id, const std::string& spec = "",
                             const std::string& backend = "");
  Result<std::optional<Job>> ClaimJob(const std::optional<std::vector<std::string>>& backends = std::nullopt);
  Result<void> SetJobSpec(int64_t job_id, const std::string& spec);
  Result<void> SetJobSubmitted(int64_t job_id, const std::string& backend, const std::string& backend_id);
  Result<void> SetJobReason(int64_t job_id, const std::string& reason);
  Result<void> FinishJob(int64_t job_id, bool ok, const std::string& error = "");
  // A running job back to the queue (a retry after its machine lost it).
  Result<void> RequeueJob(int64_t job_id, const std::string& reason);
  Result<std::vector<Job>> ListJobs();
  // After a restart: jobs left running go back to the queue, but for those submitted to
  // `reattaching_backend` (a cluster the daemon follows again). Returns how many.
  Result<int> RequeueInterruptedJobs(const std::string& reattaching_backend = "");

  // Schedules (see sched/schedule.hpp); their plants must be registered.
  Result<int64_t> AddSchedule(const sched::Schedule& schedule);
  // The plants a slot of the schedule is for now: its plants, then its groups' members, once each.
  Result<std::vector<std::string>> ScheduledPlants(const sched::Schedule& schedule);
  Result<std::vector<std::string>> PlantsInGroup(const std::string& group);
  Result<std::vector<sched::Schedule>> ListSchedules();
  Result<void> DeleteSchedule(int64_t id);
  Result<void> SetScheduleChecked(int64_t id, const std::string& utc);

  // Traits of a scan as a new measurement, beside those stored before (a scan re-measured with
  // other settings keeps both; queries give the latest unless asked for all). A job stores once:
  // storing again for the same job id changes nothing and returns the first measurement's id.
  Result<int64_t> StoreTraits(int64_t scan_id, const Provenance& provenance,
                              const std::vector<std::pair<std::string, std::pair<double, std::string>>>& traits,
                              const std::vector<OrganValue>& organs = {},
                              const std::map<std::string, TraitUncertainty>& uncertainty = {});
  Result<std::vector<Measurement>> ListMeasurements(int64_t scan_id);
  Result<std::vector<TraitRow>> QueryTraits(const TraitFilter& filter);
  // Organ traits of each scan's latest measurement (or every one), by plant, scan, organ, trait.
  Result<std::vector<OrganRow>> QueryOrgans(const TraitFilter& filter);

  // The climate log (store/climate_log.cpp): samples added all or none; queried by time, oldest
  // first (empty bounds: any).
  Result<void> AddClimateSamples(const std::vector<ClimateSample>& samples);
  Result<std::vector<ClimateSample>> QueryClimate(const std::string& from_utc, const std::string& to_utc);

 private:
  explicit Database(std::unique_ptr<SQLite::Database> db, std::string path);
  Result<void> Migrate();
  // Guard (database.cpp) under the lock: the one way a member reaches the connection.
  template <class F>
  auto Locked(const std::string& what, F&& f) -> decltype(auto);

  mutable std::recursive_mutex mutex_;  // recursive: a call may build on another (AddPlant on FindPlant)
  std::unique_ptr<SQLite::Database> db_;
  std::string path_;
};

}  // namespace phenorig::store
