#include "scan_service.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "acquire/scan_sequence.hpp"

namespace phenorig::daemon {
namespace fs = std::filesystem;

ScanService::ScanService(ScanServiceOptions options, store::Database& db, std::mutex& db_mutex, EventBus& events, StoredFn stored)
    : options_(std::move(options)), db_(db), db_mutex_(db_mutex), events_(events), stored_(std::move(stored)) {}

ScanService::~ScanService() { Stop(); }

Result<void> ScanService::Start() {
  auto scans = db_.ListScans();
  if (!scans) return tl::unexpected(scans.error());
  for (const auto& scan : *scans)
    if (scan.state == store::ScanState::kQueued) queue_.push_back(scan.id);
  thread_ = std::thread([this] { Loop(); });
  return {};
}

void ScanService::Stop() {
  stopping_ = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    cancel_ = current_;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void ScanService::Enqueue(int64_t scan_id) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(scan_id);
  }
  wake_.notify_all();
}

nlohmann::json ScanService::CurrentScan() {
  std::lock_guard<std::mutex> lock(mutex_);
  return current_ != 0 ? progress_ : nlohmann::json(nullptr);
}

Result<nlohmann::json> ScanService::WithIdleRig(const std::string& what,
                                                const std::function<Result<nlohmann::json>()>& operate) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (current_ != 0) return Fail(ErrorCode::kRefused, "scan " + std::to_string(current_) + " holds the rig: cancel it or wait for it to end");
    if (!operating_.empty()) return Fail(ErrorCode::kRefused, "the rig is busy " + operating_);
    operating_ = what;
  }
  // Released however `operate` ends (a throw among it): a mark left set would hold every scan.
  struct Release {
    ScanService* s;
    ~Release() {
      {
        std::lock_guard<std::mutex> lock(s->mutex_);
        s->operating_.clear();
      }
      s->wake_.notify_all();
    }
  } release{this};
  return operate();
}

std::string ScanService::Operating() {
  std::lock_guard<std::mutex> lock(mutex_);
  return operating_;
}

size_t ScanService::Queued() {
  std::lock_guard<std::mutex> lock(mutex_);
  return queue_.size();
}

Result<int64_t> ScanService::StartScan(const std::string& plant_id, const std::string& stage_in) {
  std::lock_guard<std::mutex> db_lock(db_mutex_);
  auto plant = db_.FindPlant(plant_id);
  if (!plant) return tl::unexpected(plant.error());
  if (!*plant) return Fail(ErrorCode::kNotFound, "unknown plant " + plant_id + " (register it with `phenorig plants add`)");
  const std::string stage = stage_in.empty() ? ((*plant)->stage.empty() ? "V3" : (*plant)->stage) : stage_in;
  auto id = db_.CreateScan((*plant)->id, stage, "", options_.rig.acquisition.ImagesFor(stage));
  if (!id) return id;
  Enqueue(*id);
  events_.Emit({{"event", "scan"}, {"scan", *id}, {"plant", (*plant)->id}, {"state", "queued"}});
  return *id;
}

Result<void> ScanService::CancelScan(int64_t scan_id) {
  std::lock_guard<std::mutex> db_lock(db_mutex_);
  auto scan = db_.GetScan(scan_id);
  if (!scan) return tl::unexpected(scan.error());
  if (!*scan) return Fail(ErrorCode::kNotFound, "no scan " + std::to_string(scan_id));
  if (store::IsFinal((*scan)->state))
    return Fail(ErrorCode::kRefused, "scan " + std::to_string(scan_id) + " is already " + store::ScanStateName((*scan)->state));
  std::lock_guard<std::mutex> lock(mutex_);
  if (current_ == scan_id) {
    cancel_ = scan_id;  // the scan thread stops the table and records it
    return {};
  }
  queue_.erase(std::remove(queue_.begin(), queue_.end(), scan_id), queue_.end());
  return db_.SetScanState(scan_id, store::ScanState::kCancelled, "cancelled before it started");
}

Result<int64_t> ScanService::PlantPlaced(const std::string& code) {
  std::string plant_id;
  {
    std::lock_guard<std::mutex> db_lock(db_mutex_);
    auto plant = db_.FindPlant(code);
    if (!plant) return tl::unexpected(plant.error());
    if (!*plant) return Fail(ErrorCode::kNotFound, "unknown plant " + code + " (no plant has that id or barcode)");
    plant_id = (*plant)->id;
    auto scans = db_.ListScans(plant_id);
    if (!scans) return tl::unexpected(scans.error());
    for (const auto& scan : *scans)
      if (scan.state == store::ScanState::kWaiting) {
        if (auto ok = db_.SetScanState(scan.id, store::ScanState::kQueued, scan.reason); !ok) return tl::unexpected(ok.error());
        Enqueue(scan.id);
        events_.Emit({{"event", "scan"}, {"scan", scan.id}, {"plant", plant_id}, {"state", "queued"}, {"reason", "placed on the table"}});
        return scan.id;
      }
  }
  return StartScan(plant_id, "");
}

void ScanService::Loop() {
  for (;;) {
    int64_t id = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || (!queue_.empty() && operating_.empty()); });
      if (stopping_) return;
      id = queue_.front();
      queue_.pop_front();
      current_ = id;
      progress_ = {{"id", id}, {"state", "homing"}};
    }
    Run(id);
    std::lock_guard<std::mutex> lock(mutex_);
    current_ = 0;
  }
}

void ScanService::Run(int64_t id) {
  auto set_state = [&](store::ScanState state, const std::string& reason = "", int taken = -1) {
    std::lock_guard<std::mutex> db_lock(db_mutex_);
    if (auto ok = db_.SetScanState(id, state, reason, taken); !ok) {
      // The store itself failed (a full disk, say): the record keeps its last state, and a restart
      // marks an unfinished scan failed. Say so where the operator looks.
      std::cerr << "<3>phenorigd: scan " << id << ": cannot record '" << store::ScanStateName(state)
                << (reason.empty() ? "" : " (" + reason + ")") << "': " << ok.error().message << "\n";
      return false;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      progress_["state"] = store::ScanStateName(state);
    }
    events_.Emit({{"event", "scan"}, {"scan", id}, {"state", store::ScanStateName(state)}, {"reason", reason}});
    return true;
  };
  store::ScanRecord scan;
  {
    std::lock_guard<std::mutex> db_lock(db_mutex_);
    auto rec = db_.GetScan(id);
    if (!rec || !*rec) return;
    scan = **rec;
  }
  const std::string folder_rel =
      (fs::path("scans") / scan.plant_id / (scan.created_utc.substr(0, 10) + "_" + std::to_string(id))).string();
  const std::string folder = (fs::path(options_.data_dir) / folder_rel).string();
  acquire::ScanRequest request;
  request.folder = folder;
  request.plant_id = scan.plant_id;
  request.stage = scan.stage;
  request.camera_id = options_.camera_id;
  request.images = scan.images_planned;
  request.cancelled = [&] { return cancel_ == id; };
  request.on_note = [&](const std::string& what) { events_.Emit({{"event", "turntable"}, {"note", what}}); };
  request.on_step = [&](acquire::ScanStep step, int frames) {
    if (step == acquire::ScanStep::kHoming) return (void)set_state(store::ScanState::kHoming);
    if (step == acquire::ScanStep::kAcquiring) return (void)set_state(store::ScanState::kAcquiring);
    set_state(store::ScanState::kVerifying, "", frames);
    std::lock_guard<std::mutex> db_lock(db_mutex_);
    (void)db_.SetScanFolder(id, folder_rel);
  };
  request.on_progress = [&](const acquire::TurnProgress& p) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      progress_ = {{"id", id}, {"plant", scan.plant_id}, {"state", "acquiring"}, {"stage", p.stage},
                           {"frames", p.frames}, {"planned", p.planned}, {"angle_deg", p.angle_deg}};
    }
    events_.Emit({{"event", "progress"}, {"scan", id}, {"stage", p.stage}, {"frames", p.frames}, {"planned", p.planned},
          {"angle_deg", p.angle_deg}});
  };
  const acquire::ScanOutcome outcome = acquire::RunScan(options_.rig, request);
  using Outcome = acquire::ScanOutcome::State;
  if (outcome.state == Outcome::kCancelled) return (void)set_state(store::ScanState::kCancelled, outcome.reason);
  if (outcome.state == Outcome::kFailed) return (void)set_state(store::ScanState::kFailed, outcome.reason);
  set_state(store::ScanState::kStored, "", outcome.frames);
  if (stored_) stored_(id, folder);
}

}  // namespace phenorig::daemon
