// phenorigd's HTTP JSON API under /api/ (api/openapi.yaml describes it): status, the rig,
// plants, scans and their frames and clouds, jobs, traits, and a Server-Sent Events stream of
// progress; and the dashboard's static files at / (from web_dir, when it is built). Errors are
// JSON {"error": "..."} with a 4xx status; with a token set, every request under /api/ needs
// "Authorization: Bearer <token>" (the dashboard's files need none: they hold no data).
#pragma once
#include <string>

namespace httplib {
class Server;
}

namespace phenorig::daemon {

class RigService;

void InstallRoutes(httplib::Server& server, RigService& service, const std::string& token, const std::string& web_dir);

}  // namespace phenorig::daemon
