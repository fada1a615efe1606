// cpp-httplib's server with a gate in front of its workers. httplib gives each connection a
// worker thread from the moment it is accepted, so 200 clients that send their headers a line a
// second (or browsers idling on keep-alive) hold every worker and the API stops answering.
// Here a connection reaches a worker only once its whole header block has arrived: until then
// it waits in one epoll thread, with a deadline, a header size limit, and caps on connections in
// all and per client address. After a response a kept-alive connection goes back to the gate,
// not to sleep in a worker. The listen backlog is raised from httplib's 5.
#pragma once
#include <httplib.h>

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>

namespace phenorig::daemon {

struct GateLimits {
  size_t workers = 32;                 // requests handled at once (an SSE subscriber holds one)
  size_t max_connections = 8192;       // open in all; more are answered 503 and closed
  size_t max_per_client = 4096;        // open from one address
  double header_timeout_s = 10;        // from a connection's arrival (or its last response) to its whole header
  double body_timeout_s = 60;          // from the header to the end of the body
  double io_timeout_s = 5;             // for any one read or write once a worker has it
  size_t max_header_bytes = 16 << 10;  // a larger header block is answered 431
  size_t keep_alive_requests = 100;    // requests on one connection before it is closed
  int backlog = 4096;                  // connections the kernel queues before accepting
};

class GuardedServer : public httplib::Server {
 public:
  explicit GuardedServer(GateLimits limits = {});
  ~GuardedServer() override;

  // bind_to_port, then the larger backlog; false with errno set when the address is not ours.
  bool Bind(const std::string& host, int port);
  // Serves until Stop(); returns when the accept loop ends.
  bool Serve();
  // Stops accepting, closes waiting connections, ends the ones in workers (an SSE stream among
  // them) and waits for the workers.
  void Stop();

  struct Counts {
    size_t open = 0, waiting = 0, refused = 0, timed_out = 0;
  };
  Counts counts() const;

  struct Connection;

 private:
  // httplib calls this for each accepted socket, on the accept thread itself (our task queue
  // runs work at once): the socket goes into the gate and the accept loop goes on.
  bool process_and_close_socket(socket_t sock) override;
  void GateLoop();
  void Admit(std::shared_ptr<Connection> c);  // into the gate, or straight to a worker
  void Handle(std::shared_ptr<Connection> c);  // on a worker: one request
  void Close(const std::shared_ptr<Connection>& c);

  GateLimits limits_;
  int epoll_ = -1, wake_ = -1;  // wake_: an eventfd that ends GateLoop
  std::atomic<bool> stopping_{false};
  std::unique_ptr<httplib::ThreadPool> workers_;
  std::thread gate_;
  mutable std::mutex mutex_;
  std::map<int, std::shared_ptr<Connection>> waiting_;  // fd -> connection in the gate
  std::set<std::shared_ptr<Connection>> busy_;          // in a worker
  std::map<std::string, size_t> per_client_;
  size_t refused_ = 0, timed_out_ = 0;
};

}  // namespace phenorig::daemon
