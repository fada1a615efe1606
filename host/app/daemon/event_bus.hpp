// The daemon's progress events (JSON objects: scan states, turn progress, jobs) to every
// subscriber (the API's Server-Sent Events, the journal), each stamped with its time. Safe from
// any thread; a listener runs on the thread that emits, so it must not block.
#pragma once
#include <functional>
#include <map>
#include <mutex>

#include <nlohmann/json.hpp>

#include "store/scan_folder.hpp"

namespace phenorig::daemon {

class EventBus {
 public:
  using Listener = std::function<void(const nlohmann::json&)>;

  int Subscribe(Listener listener) {
    std::lock_guard<std::mutex> lock(mutex_);
    listeners_[next_] = std::move(listener);
    return next_++;
  }
  void Unsubscribe(int id) {
    std::lock_guard<std::mutex> lock(mutex_);
    listeners_.erase(id);
  }
  void Emit(nlohmann::json event) {
    event["time_utc"] = store::UtcNowIso();
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [id, listener] : listeners_) listener(event);
  }

 private:
  std::mutex mutex_;
  std::map<int, Listener> listeners_;
  int next_ = 1;
};

}  // namespace phenorig::daemon
