// phenorigd's HTTP routes, by what they serve (http_api.cpp installs them with the status,
// the event stream and the error handlers).
#pragma once

namespace httplib {
class Server;
}

namespace phenorig::daemon {

class RigService;

void InstallPlantRoutes(httplib::Server& server, RigService& service);
void InstallScanRoutes(httplib::Server& server, RigService& service);
void InstallJobRoutes(httplib::Server& server, RigService& service);
void InstallAnalysisRoutes(httplib::Server& server, RigService& service);
void InstallRigRoutes(httplib::Server& server, RigService& service);
void InstallViewRoutes(httplib::Server& server, RigService& service);

}  // namespace phenorig::daemon
