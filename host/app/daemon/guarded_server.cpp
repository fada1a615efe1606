#include "guarded_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <vector>

namespace phenorig::daemon {

using Clock = std::chrono::steady_clock;

struct GuardedServer::Connection {
  int fd = -1;
  std::string ip;
  int port = 0;
  std::string buffer;  // bytes read but not yet handed to httplib, from `head` on
  size_t head = 0;
  Clock::time_point deadline;
  size_t served = 0;
  bool HeaderComplete() const { return buffer.find("\r\n\r\n", head) != std::string::npos; }
  size_t Buffered() const { return buffer.size() - head; }
};

namespace {

Clock::duration Seconds(double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); }

int MillisUntil(Clock::time_point t, double cap_s) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(t - Clock::now()).count();
  return static_cast<int>(std::clamp<long long>(left, 0, static_cast<long long>(cap_s * 1000)));
}

// A short answer written straight to a socket the gate gives up on.
void Answer(int fd, const char* status, const std::string& message) {
  const std::string body = "{\"error\": \"" + message + "\"}\n";
  const std::string reply = std::string("HTTP/1.1 ") + status + "\r\nContent-Type: application/json\r\nConnection: close\r\n" +
                            "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  (void)!send(fd, reply.data(), reply.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
}

// What httplib reads and writes through: the gate's buffered bytes first, then the socket, each
// wait bounded by the I/O timeout and the body by its deadline.
class ConnectionStream : public httplib::Stream {
 public:
  ConnectionStream(GuardedServer::Connection& c, const GateLimits& l)
      : c_(c), limits_(l), body_deadline_(Clock::now() + Seconds(l.body_timeout_s)) {}

  bool is_readable() const override { return c_.Buffered() > 0 || Wait(POLLIN, MillisUntil(body_deadline_, limits_.io_timeout_s)); }
  bool is_writable() const override { return Wait(POLLOUT, static_cast<int>(limits_.io_timeout_s * 1000)); }

  ssize_t read(char* ptr, size_t size) override {
    if (c_.Buffered() > 0) {
      const size_t n = std::min(size, c_.Buffered());
      std::memcpy(ptr, c_.buffer.data() + c_.head, n);
      c_.head += n;
      if (c_.head == c_.buffer.size()) c_.buffer.clear(), c_.head = 0;
      return static_cast<ssize_t>(n);
    }
    for (;;) {
      if (!Wait(POLLIN, MillisUntil(body_deadline_, limits_.io_timeout_s))) return -1;
      const ssize_t n = recv(c_.fd, ptr, size, 0);
      if (n >= 0) return n;
      if (errno != EAGAIN && errno != EINTR) return -1;
    }
  }

  ssize_t write(const char* ptr, size_t size) override {
    for (;;) {
      if (!Wait(POLLOUT, static_cast<int>(limits_.io_timeout_s * 1000))) return -1;
      const ssize_t n = send(c_.fd, ptr, size, MSG_NOSIGNAL);
      if (n >= 0) return n;
      if (errno != EAGAIN && errno != EINTR) return -1;
    }
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override { ip = c_.ip, port = c_.port; }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    ip.clear(), port = 0;
    if (getsockname(c_.fd, reinterpret_cast<sockaddr*>(&a), &len) != 0 || a.ss_family != AF_INET) return;
    const auto* in = reinterpret_cast<const sockaddr_in*>(&a);
    char text[INET_ADDRSTRLEN];
    inet_ntop(AF_INET, &in->sin_addr, text, sizeof text);
    ip = text, port = ntohs(in->sin_port);
  }
  socket_t socket() const override { return c_.fd; }

 private:
  bool Wait(short events, int ms) const {
    pollfd p{c_.fd, events, 0};
    int r;
    while ((r = poll(&p, 1, ms)) < 0 && errno == EINTR) {
    }
    return r > 0 && (p.revents & (events | POLLHUP | POLLERR)) != 0;
  }
  GuardedServer::Connection& c_;
  const GateLimits& limits_;
  Clock::time_point body_deadline_;
};

// httplib hands each accepted socket to its task queue; ours runs the hand-over at once.
class RunAtOnce : public httplib::TaskQueue {
 public:
  void enqueue(std::function<void()> fn) override { fn(); }
  void shutdown() override {}
};

}  // namespace

GuardedServer::GuardedServer(GateLimits limits) : limits_(limits) {
  // Every open connection is a descriptor: take what the hard limit allows.
  rlimit files{};
  if (getrlimit(RLIMIT_NOFILE, &files) == 0 && files.rlim_cur < files.rlim_max) {
    files.rlim_cur = files.rlim_max;
    setrlimit(RLIMIT_NOFILE, &files);
  }
  if (getrlimit(RLIMIT_NOFILE, &files) == 0 && files.rlim_cur != RLIM_INFINITY && files.rlim_cur < limits_.max_connections + 128)
    limits_.max_connections = files.rlim_cur > 256 ? files.rlim_cur - 128 : 128;
  epoll_ = epoll_create1(EPOLL_CLOEXEC);
  wake_ = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  epoll_event e{};
  e.events = EPOLLIN;
  e.data.fd = wake_;
  epoll_ctl(epoll_, EPOLL_CTL_ADD, wake_, &e);
  workers_ = std::make_unique<httplib::ThreadPool>(limits_.workers);
  new_task_queue = [] { return new RunAtOnce; };
  gate_ = std::thread([this] { GateLoop(); });
}

GuardedServer::~GuardedServer() {
  Stop();
  close(epoll_);
  close(wake_);
}

bool GuardedServer::Bind(const std::string& host, int port) {
  if (!bind_to_port(host, port)) return false;
  // httplib listens with a backlog of 5: listening again on the same socket sets a larger one.
  return ::listen(svr_sock_, limits_.backlog) == 0;
}

bool GuardedServer::Serve() { return listen_after_bind(); }

void GuardedServer::Stop() {
  if (stopping_.exchange(true)) return;
  stop();
  const uint64_t one = 1;
  (void)!::write(wake_, &one, sizeof one);
  if (gate_.joinable()) gate_.join();
  std::vector<std::shared_ptr<Connection>> waiting, busy;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [fd, c] : waiting_) waiting.push_back(c);
    busy.assign(busy_.begin(), busy_.end());
  }
  for (auto& c : waiting) Close(c);
  for (auto& c : busy) shutdown(c->fd, SHUT_RDWR);  // a worker reading or streaming gives up at once
  workers_->shutdown();
}

GuardedServer::Counts GuardedServer::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return {waiting_.size() + busy_.size(), waiting_.size(), refused_, timed_out_};
}

bool GuardedServer::process_and_close_socket(socket_t sock) {
  auto c = std::make_shared<Connection>();
  c->fd = sock;
  sockaddr_storage peer{};
  socklen_t len = sizeof peer;
  if (getpeername(sock, reinterpret_cast<sockaddr*>(&peer), &len) == 0 && peer.ss_family == AF_INET) {
    const auto* in = reinterpret_cast<const sockaddr_in*>(&peer);
    char text[INET_ADDRSTRLEN];
    inet_ntop(AF_INET, &in->sin_addr, text, sizeof text);
    c->ip = text, c->port = ntohs(in->sin_port);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const size_t open = waiting_.size() + busy_.size();
    const auto client = per_client_.find(c->ip);
    if (stopping_ || open >= limits_.max_connections || (client != per_client_.end() && client->second >= limits_.max_per_client)) {
      ++refused_;
      Answer(sock, "503 Service Unavailable", "too many connections; try again");
      close(sock);
      return false;
    }
    ++per_client_[c->ip];
  }
  fcntl(sock, F_SETFL, fcntl(sock, F_GETFL) | O_NONBLOCK);
  const int one = 1;
  setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);  // the body must not wait for a delayed ACK
  c->deadline = Clock::now() + Seconds(limits_.header_timeout_s);
  Admit(std::move(c));
  return true;
}

void GuardedServer::Admit(std::shared_ptr<Connection> c) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!stopping_ && c->HeaderComplete()) {
      busy_.insert(c);
      workers_->enqueue([this, c] { Handle(c); });
      return;
    }
    if (!stopping_) {
      epoll_event e{};
      e.events = EPOLLIN | EPOLLRDHUP;
      e.data.fd = c->fd;
      waiting_[c->fd] = c;
      epoll_ctl(epoll_, EPOLL_CTL_ADD, c->fd, &e);
      return;
    }
    busy_.insert(c);  // stopping: Close() below takes it out again
  }
  Close(c);
}

void GuardedServer::GateLoop() {
  std::vector<epoll_event> events(256);
  std::vector<char> chunk(16 << 10);
  for (;;) {
    const int n = epoll_wait(epoll_, events.data(), static_cast<int>(events.size()), 200);
    if (stopping_) return;
    std::vector<std::shared_ptr<Connection>> to_close, ready;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (int i = 0; i < n; ++i) {
        const auto it = waiting_.find(events[i].data.fd);
        if (it == waiting_.end()) continue;
        const std::shared_ptr<Connection> c = it->second;
        bool closed = false;
        for (;;) {
          const ssize_t got = recv(c->fd, chunk.data(), chunk.size(), 0);
          if (got > 0) {
            c->buffer.append(chunk.data(), static_cast<size_t>(got));
            if (c->Buffered() > limits_.max_header_bytes) break;
            continue;
          }
          closed = got == 0 || (errno != EAGAIN && errno != EINTR);
          break;
        }
        if (c->HeaderComplete()) {
          ready.push_back(c);
        } else if (c->Buffered() > limits_.max_header_bytes) {
          Answer(c->fd, "431 Request Header Fields Too Large", "the request's header is over 16 KiB");
          to_close.push_back(c);
        } else if (closed) {
          to_close.push_back(c);
        }
      }
      // Deadlines: a header that has not arrived in time will not be waited for.
      const auto now = Clock::now();
      for (const auto& [fd, c] : waiting_)
        if (now > c->deadline && std::find(ready.begin(), ready.end(), c) == ready.end()) {
          Answer(c->fd, "408 Request Timeout", "the request's header did not arrive in time");
          ++timed_out_;
          to_close.push_back(c);
        }
      for (const auto& c : ready) {
        epoll_ctl(epoll_, EPOLL_CTL_DEL, c->fd, nullptr);
        waiting_.erase(c->fd);
        busy_.insert(c);
        workers_->enqueue([this, c] { Handle(c); });
      }
    }
    for (const auto& c : to_close) Close(c);
  }
}

void GuardedServer::Handle(std::shared_ptr<Connection> c) {
  ConnectionStream stream(*c, limits_);
  const bool last = c->served + 1 >= limits_.keep_alive_requests || stopping_;
  bool closed = false;
  const bool ok = process_request(stream, last, closed, nullptr);
  ++c->served;
  if (!ok || closed || last || stopping_) return Close(c);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    busy_.erase(c);
  }
  c->deadline = Clock::now() + Seconds(limits_.header_timeout_s);
  Admit(std::move(c));  // kept alive: back to the gate until its next request has arrived
}

void GuardedServer::Close(const std::shared_ptr<Connection>& c) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool was_waiting = waiting_.erase(c->fd) > 0;
  const bool was_busy = busy_.erase(c) > 0;
  if (!was_waiting && !was_busy) return;  // closed already
  if (was_waiting) epoll_ctl(epoll_, EPOLL_CTL_DEL, c->fd, nullptr);
  if (auto it = per_client_.find(c->ip); it != per_client_.end() && --it->second == 0) per_client_.erase(it);
  close(c->fd);
}

}  // namespace phenorig::daemon
