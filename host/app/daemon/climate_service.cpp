#include "climate_service.hpp"
#include "util/clock.hpp"

#include <chrono>
#include <ctime>

#include "plc/turntable_client.hpp"

namespace phenorig::daemon {

namespace {

std::string NowUtc() {
  const std::time_t t = Now();
  std::tm tm{};
  gmtime_r(&t, &tm);
  char s[32];
  std::strftime(s, sizeof s, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return s;
}

}  // namespace

void ClimateService::Start() {
  if (rig_.climate.sample_interval_s <= 0) return;
  thread_ = std::thread([this] { Loop(); });
}

void ClimateService::Stop() {
  stopping_ = true;
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::optional<store::ClimateSample> ClimateService::Latest() {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

store::ClimateSample ClimateService::SampleNow() {
  store::ClimateSample s;
  s.time_utc = NowUtc();
  s.source = "controller";
  Result<plc::ClimateStatus> climate = plc::ClimateStatus{};
  if (auto options = rig::TurntableClientOptions(rig_); !options) {
    climate = tl::unexpected(options.error());
  } else if (auto client = plc::TurntableClient::Connect(*options); !client) {
    climate = tl::unexpected(client.error());
  } else {
    climate = (*client)->ReadClimate();
  }
  if (!climate) {
    s.status = "unreachable";
  } else {
    s.status = plc::SensorStateName(climate->temperature);
    if (climate->temperature == plc::SensorState::kOk) s.temperature_c = climate->temperature_c;
    if (climate->humidity == plc::SensorState::kOk) s.humidity_pct = climate->humidity_pct;
  }
  if (auto ok = db_.AddClimateSamples({s}); !ok)
    events_.Emit({{"event", "climate"}, {"error", ok.error().message}});
  {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = s;
  }
  nlohmann::json e = {{"event", "climate"}, {"status", s.status}, {"time_utc", s.time_utc}};
  if (s.temperature_c) e["temperature_c"] = *s.temperature_c;
  if (s.humidity_pct) e["humidity_pct"] = *s.humidity_pct;
  if (!climate) e["error"] = climate.error().message;
  events_.Emit(e);
  return s;
}

void ClimateService::Loop() {
  const bool rtu = rig_.turntable.connect.rfind("rtu:", 0) == 0;
  const auto interval = std::chrono::duration<double>(RealSeconds(rig_.climate.sample_interval_s));
  while (!stopping_) {
    if (!(rtu && rig_busy_())) SampleNow();
    std::unique_lock<std::mutex> lock(mutex_);
    // On an RTU line held by a scan, look again every 10 s rather than a whole interval later.
    const auto wait = rtu && rig_busy_() ? std::chrono::duration<double>(RealSeconds(10)) : interval;
    wake_.wait_for(lock, wait, [this] { return stopping_.load(); });
  }
}

}  // namespace phenorig::daemon
