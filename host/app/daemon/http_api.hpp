// phenorigd's HTTP JSON API under /api/ (api/openapi.yaml describes it): status, plants, scans
// and their frames, jobs, traits, and a Server-Sent Events stream of progress. Errors are JSON
// {"error": "..."} with a 4xx status; with a token set, every request needs
// "Authorization: Bearer <token>".
#pragma once
#include <string>

namespace httplib {
class Server;
}

namespace phenorig::daemon {

class RigService;

void InstallRoutes(httplib::Server& server, RigService& service, const std::string& token);

}  // namespace phenorig::daemon
