// A one-off schedule slot of this very second (local time, as an operator writes one): due at the
// schedules' next check. For the tests of the store and of the daemon's schedules alike.
#pragma once
#include <ctime>
#include <string>
#include <vector>

#include "sched/schedule.hpp"

namespace phenorig::testing {

inline sched::Schedule OnceNow(const std::vector<std::string>& plants, const std::string& name = "now") {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char local[32];
  std::strftime(local, sizeof local, "%Y-%m-%dT%H:%M:%S", &tm);
  sched::Schedule s;
  s.name = name;
  s.plants = plants;
  s.once_local = local;
  return s;
}

}  // namespace phenorig::testing
