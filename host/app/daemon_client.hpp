// One request from a CLI command to phenorigd: its address from --url, PHENORIG_URL or the
// default, the API token from PHENORIG_TOKEN (never on the command line, where ps shows it), and
// a reply or one line saying what went wrong (unreachable, or the API's own error message).
#pragma once
#include <string>

namespace phenorig::app {

struct DaemonReply {
  int status = 0;
  std::string body;
  std::string error;  // transport or HTTP error, for the user; empty on success
};

// url: --url's value (empty: PHENORIG_URL, else http://127.0.0.1:8750).
std::string DaemonUrl(const std::string& url);
// method: GET, POST or DELETE; path with its query.
DaemonReply CallDaemon(const std::string& url, const std::string& method, const std::string& path, const std::string& body = "",
                       const std::string& type = "application/json", int read_timeout_s = 60);
// A query parameter's value, percent-encoded.
std::string QueryValue(const std::string& value);

}  // namespace phenorig::app
