#include "http_api.hpp"

// http_util.hpp first: it includes Eigen before httplib (see there).
#include "http_util.hpp"
#include "http_routes.hpp"

#include <condition_variable>
#include <deque>
#include <mutex>

namespace phenorig::daemon {
using namespace http;

void InstallRoutes(httplib::Server& server, RigService& service, const std::string& token, const std::string& web_dir) {
  server.set_pre_routing_handler([token](const httplib::Request& req, httplib::Response& res) {
    if (token.empty() || req.path.rfind("/api/", 0) != 0) return httplib::Server::HandlerResponse::Unhandled;
    if (req.get_header_value("Authorization") == "Bearer " + token) return httplib::Server::HandlerResponse::Unhandled;
    SendError(res, 401, "this phenorigd needs \"Authorization: Bearer <token>\" (phenorig reads PHENORIG_TOKEN)");
    return httplib::Server::HandlerResponse::Handled;
  });

  // The dashboard: a built front-end's files, or a page that says how to build it.
  if (!web_dir.empty() && server.set_mount_point("/", web_dir)) {
    server.set_file_extension_and_mimetype_mapping("js", "text/javascript");
  } else {
    server.Get("/", [web_dir](const httplib::Request&, httplib::Response& res) {
      res.set_content("<!doctype html><title>phenorigd</title><p>phenorigd serves its API under <a href=\"/api/status\">/api/</a>; "
                      "the dashboard is not built" + std::string(web_dir.empty() ? "" : " (no " + web_dir + ")") +
                      ": run <code>tools/web.sh</code> and restart phenorigd.</p>",
                      "text/html");
    });
  }

  server.Get("/api/status", [&](const httplib::Request&, httplib::Response& res) { Reply(res, 200, service.Status()); });

  InstallPlantRoutes(server, service);
  InstallScanRoutes(server, service);
  InstallJobRoutes(server, service);
  InstallAnalysisRoutes(server, service);
  InstallRigRoutes(server, service);
  InstallViewRoutes(server, service);

  // Server-Sent Events: one "data:" line per progress event, for as long as the client stays.
  server.Get("/api/events", [&](const httplib::Request&, httplib::Response& res) {
    struct Queue {
      std::mutex m;
      std::condition_variable cv;
      std::deque<std::string> events;
    };
    auto q = std::make_shared<Queue>();
    const int id = service.Subscribe([q](const json& e) {
      std::lock_guard<std::mutex> lock(q->m);
      if (q->events.size() < 1000) q->events.push_back("data: " + e.dump() + "\n\n");
      q->cv.notify_one();
    });
    res.set_chunked_content_provider(
        "text/event-stream",
        [q](size_t, httplib::DataSink& sink) {
          std::unique_lock<std::mutex> lock(q->m);
          q->cv.wait_for(lock, std::chrono::seconds(15), [&] { return !q->events.empty(); });
          if (q->events.empty()) return sink.write(": keep-alive\n\n", 14);
          while (!q->events.empty()) {
            const std::string e = std::move(q->events.front());
            q->events.pop_front();
            if (!sink.write(e.data(), e.size())) return false;
          }
          return true;
        },
        [&service, id](bool) { service.Unsubscribe(id); });
  });

  // httplib's own refusals (a body over the limit, a malformed request) and unknown routes get
  // a JSON message of the same shape as every other error.
  server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    switch (res.status) {
      case 404: return SendError(res, 404, "no such endpoint: " + req.method + " " + req.path);
      case 413: return SendError(res, 413, "the request body is larger than phenorigd takes");
      case 414: return SendError(res, 414, "the request's URI is too long");
      case 400: return SendError(res, 400, "a malformed HTTP request");
      default: return SendError(res, res.status, "HTTP status " + std::to_string(res.status));
    }
  });
  // A handler that throws is a bug of ours: say so, not "no such endpoint".
  server.set_exception_handler([](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown exception";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    SendError(res, 500, "internal error in " + req.method + " " + req.path + ": " + what);
  });
}

}  // namespace phenorig::daemon
