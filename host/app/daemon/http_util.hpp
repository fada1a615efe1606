// What phenorigd's HTTP routes share: JSON replies and errors (one printable line, a status
// from the error's code), ids from the path, request bodies checked for size and shape, and the
// JSON form of plants, scans, jobs and a scan's quality figures.
#pragma once
// Eigen (through rig_service.hpp) before httplib: httplib pulls in <resolv.h>, whose `_res`
// macro would rewrite an Eigen parameter name.
#include "rig_service.hpp"

#include <httplib.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace phenorig::daemon::http {

using nlohmann::json;

// Bodies of JSON requests; a plant import may be larger (store::kMaxImportBytes).
inline constexpr size_t kMaxJsonBodyBytes = 1 << 20;

// A JSON body that cannot fail: text from a client or a file that is not UTF-8 is replaced.
void Reply(httplib::Response& res, int status, const json& body);
// Messages quote what a client sent: one printable line, however hostile the input.
void SendError(httplib::Response& res, int status, const std::string& message);
// The numeric id in a route's capture `index`, or a 400 saying it is not one.
std::optional<int64_t> PathId(const httplib::Request& req, httplib::Response& res, int index, const char* what);
// 400 for bad input, 404 for what does not exist, 409 for what the rig refuses now (a latched
// fault among it), 503 for hardware that does not answer, else 500.
int StatusFor(const Error& e);
// A JSON object body, or a 400 (413 when too large) naming what is wrong with it.
std::optional<json> Body(const httplib::Request& req, httplib::Response& res);
// A string field ("" when absent or null); throws json::type_error for any other type.
std::string Field(const json& j, const char* key);
// A file name with no path in it.
bool IsSafeName(const std::string& name);

// The folder of the job that made a scan's latest measurement (plant.ply, organs.ply, traits.json
// there); "" when it has none.
std::string LatestWorkdir(RigService& service, int64_t scan_id);

json PlantJson(const store::Plant& p);
json JobJson(const store::Job& j);
json ScanJson(const store::ScanRecord& s);
// The figures that say how far a scan's reconstruction can be trusted, from its recon.json.
json QualityOf(const json& recon);

}  // namespace phenorig::daemon::http
