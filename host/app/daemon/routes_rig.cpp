// The rig's hardware between scans: its state (controller, camera, the scan in progress), homing
// the table and clearing its faults, as `phenorig rig` does through them.
#include "http_routes.hpp"
#include "http_util.hpp"

namespace phenorig::daemon {
using namespace http;

void InstallRigRoutes(httplib::Server& server, RigService& service) {
  server.Get("/api/rig", [&](const httplib::Request&, httplib::Response& res) { Reply(res, 200, service.Rig()); });
  const auto action = [&](const char* path, Result<json> (RigService::*run)()) {
    server.Post(path, [&service, run](const httplib::Request&, httplib::Response& res) {
      auto state = (service.*run)();
      if (!state) return SendError(res, StatusFor(state.error()), state.error().message);
      Reply(res, 200, {{"controller", *state}});
    });
  };
  action("/api/rig/home", &RigService::HomeTable);
  action("/api/rig/clear-fault", &RigService::ClearTableFaults);
}

}  // namespace phenorig::daemon
