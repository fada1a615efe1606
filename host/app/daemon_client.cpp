#include "daemon_client.hpp"

#include <httplib.h>
#include <nlohmann/json.hpp>

#include <cstdlib>

namespace phenorig::app {

std::string DaemonUrl(const std::string& url) {
  if (!url.empty()) return url;
  if (const char* env = std::getenv("PHENORIG_URL"); env != nullptr && *env != '\0') return env;
  return "http://127.0.0.1:8750";
}

std::string QueryValue(const std::string& value) { return httplib::detail::encode_query_param(value); }

DaemonReply CallDaemon(const std::string& url, const std::string& method, const std::string& path, const std::string& body,
                       const std::string& type, int read_timeout_s) {
  const std::string base = DaemonUrl(url);
  httplib::Client cli(base);
  cli.set_connection_timeout(5);
  cli.set_read_timeout(read_timeout_s);
  httplib::Headers headers;
  if (const char* token = std::getenv("PHENORIG_TOKEN"); token != nullptr && *token != '\0')
    headers.emplace("Authorization", std::string("Bearer ") + token);
  httplib::Result r = method == "GET"      ? cli.Get(path.c_str(), headers)
                      : method == "DELETE" ? cli.Delete(path.c_str(), headers)
                      : method == "PATCH"  ? cli.Patch(path.c_str(), headers, body, type.c_str())
                                           : cli.Post(path.c_str(), headers, body, type.c_str());
  DaemonReply out;
  if (!r) {
    out.error = "cannot reach phenorigd at " + base + " (" + httplib::to_string(r.error()) + "): is it running? (--url or PHENORIG_URL)";
    return out;
  }
  out.status = r->status;
  out.body = r->body;
  if (r->status >= 400) {
    const nlohmann::json j = nlohmann::json::parse(r->body, nullptr, false);
    out.error = j.is_object() && j.contains("error") ? j["error"].get<std::string>() : "HTTP " + std::to_string(r->status);
  }
  return out;
}

}  // namespace phenorig::app
