// phenorigd against clients that misbehave: connections that send their headers a line a second,
// thousands of requests at once, bodies and ids far over any limit, bytes that are not UTF-8.
// The API keeps answering, every refusal is a 4xx with a JSON message, and nothing stored changes.
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "daemon_harness.hpp"

namespace phenorig {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using namespace daemon_harness;
using Clock = std::chrono::steady_clock;

int Connect(int port, bool blocking = true) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    close(fd);
    return -1;
  }
  if (!blocking) fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
  return fd;
}

double SecondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// 200 clients trickle their headers a line a second; the operator's requests must still be
// answered at once. 2 s is the bound a person at the rig would call "answering" (each request
// takes milliseconds; the bound is for a loaded 2-core machine, not a speed claim).
TEST(DaemonHostile, TwoHundredSlowHeaderConnectionsDoNotStopTheApi) {
  const std::string dir = TempDir("slowloris");
  Daemon d(RigFile(dir, 15641), dir + "/data", 18771);
  std::vector<int> slow;
  for (int i = 0; i < 200; ++i) {
    const int fd = Connect(d.port);
    ASSERT_GE(fd, 0);
    ASSERT_GT(send(fd, "GET /api/status HTTP/1.1\r\n", 26, MSG_NOSIGNAL), 0);
    slow.push_back(fd);
  }
  std::atomic<bool> done{false};
  std::thread trickle([&] {
    for (int line = 0; !done && line < 30; ++line) {
      for (int fd : slow) (void)!send(fd, "X-Slow: 1\r\n", 11, MSG_NOSIGNAL);
      for (int k = 0; k < 10 && !done; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  httplib::Client c(d.url());
  c.set_read_timeout(10);
  for (int i = 0; i < 5; ++i) {
    const auto t0 = Clock::now();
    auto r = c.Get("/api/status");
    ASSERT_TRUE(r) << "request " << i << " got no answer through 200 slow connections";
    EXPECT_EQ(r->status, 200);
    EXPECT_LT(SecondsSince(t0), 2.0) << "request " << i;
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
  }
  done = true;
  trickle.join();
  // The gate's deadline (10 s from arrival) ends them: each is answered 408 and closed.
  std::this_thread::sleep_for(std::chrono::seconds(8));
  int answered_408 = 0;
  for (int fd : slow) {
    char buf[256] = {};
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 3000) > 0 && recv(fd, buf, sizeof buf - 1, 0) > 0 && std::string(buf).find("408") != std::string::npos)
      ++answered_408;
    close(fd);
  }
  EXPECT_EQ(answered_408, 200);
}

// 2,000 connections open at once, each with a GET: every one is answered 200.
TEST(DaemonHostile, TwoThousandConcurrentGetsAllAnswer) {
  const std::string dir = TempDir("many");
  Daemon d(RigFile(dir, 15642), dir + "/data", 18772);
  const std::string request = "GET /api/plants HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n";
  std::vector<int> fds;
  for (int i = 0; i < 2000; ++i) {
    const int fd = Connect(d.port, false);
    ASSERT_GE(fd, 0) << "connection " << i;
    fds.push_back(fd);
  }
  for (int fd : fds) ASSERT_EQ(send(fd, request.data(), request.size(), MSG_NOSIGNAL), static_cast<ssize_t>(request.size()));
  std::vector<std::string> replies(fds.size());
  std::vector<bool> ended(fds.size(), false);
  size_t left = fds.size();
  const auto t0 = Clock::now();
  while (left > 0 && SecondsSince(t0) < 120) {
    std::vector<pollfd> p;
    std::vector<size_t> which;
    for (size_t i = 0; i < fds.size(); ++i)
      if (!ended[i]) p.push_back({fds[i], POLLIN, 0}), which.push_back(i);
    if (poll(p.data(), p.size(), 1000) <= 0) continue;
    for (size_t k = 0; k < p.size(); ++k) {
      if (p[k].revents == 0) continue;
      char buf[4096];
      const ssize_t n = recv(p[k].fd, buf, sizeof buf, 0);
      if (n > 0) {
        replies[which[k]].append(buf, static_cast<size_t>(n));
      } else if (n == 0 || errno != EAGAIN) {
        ended[which[k]] = true;
        --left;
      }
    }
  }
  int ok = 0;
  for (size_t i = 0; i < fds.size(); ++i) {
    ok += replies[i].rfind("HTTP/1.1 200", 0) == 0;
    close(fds[i]);
  }
  EXPECT_EQ(ok, 2000);
}

TEST(DaemonHostile, OversizedAndMalformedInputIsRefusedByNameAndNothingChanges) {
  const std::string dir = TempDir("oversized");
  Daemon d(RigFile(dir, 15643), dir + "/data", 18773);
  httplib::Client c(d.url());
  c.set_read_timeout(30);
  c.set_write_timeout(30);
  auto error_of = [](const httplib::Result& r) {
    const json j = json::parse(r->body, nullptr, false);
    return j.is_object() && j.contains("error") ? j["error"].get<std::string>() : "not a JSON error: " + r->body.substr(0, 80);
  };
  ASSERT_EQ(c.Post("/api/plants", R"({"id": "P1", "genotype": "Williams 82"})", "application/json")->status, 201);

  const std::string ten_mb = json{{"id", std::string(10 << 20, 'a')}}.dump();
  auto big = c.Post("/api/plants", ten_mb, "application/json");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  EXPECT_NE(error_of(big).find("a JSON request takes at most 1048576"), std::string::npos) << error_of(big);
  auto huge = c.Post("/api/plants", json{{"id", std::string(50 << 20, 'a')}}.dump(), "application/json");
  ASSERT_TRUE(huge);
  EXPECT_EQ(huge->status, 413);
  auto long_id = c.Post("/api/plants", json{{"id", std::string(100, 'b')}}.dump(), "application/json");
  EXPECT_EQ(long_id->status, 400);
  EXPECT_NE(error_of(long_id).find("is 100 characters long (at most 64)"), std::string::npos) << error_of(long_id);

  auto nul_csv = c.Post("/api/plants/import", std::string("id,genotype\nQ1,a\nQ2,b\0c\n", 23), "text/csv");
  EXPECT_EQ(nul_csv->status, 400);
  EXPECT_EQ(error_of(nul_csv), "upload:3: a NUL byte: not a CSV text file");
  std::string binary(4096, '\0');
  for (size_t i = 0; i < binary.size(); ++i) binary[i] = static_cast<char>((i * 131 + 7) % 256);
  auto binary_csv = c.Post("/api/plants/import", binary, "text/csv");
  EXPECT_EQ(binary_csv->status, 400) << binary_csv->body;

  auto long_scan = c.Get("/api/scans/123456789012345678901234567890");
  EXPECT_EQ(long_scan->status, 400);
  EXPECT_NE(error_of(long_scan).find("scan id '123456789012345678901234567890' is not a whole number"), std::string::npos);
  auto long_cancel = c.Post("/api/scans/99999999999999999999/cancel", "", "application/json");
  EXPECT_EQ(long_cancel->status, 400);
  auto bad_utf8 = c.Post("/api/plants", "{\"id\": \"P2\", \"genotype\": \"\xff\xfe\"}", "application/json");
  EXPECT_EQ(bad_utf8->status, 400);
  EXPECT_NE(error_of(bad_utf8).find("malformed JSON body"), std::string::npos) << error_of(bad_utf8);
  auto surrogate = c.Post("/api/plants", R"({"id": "P3", "genotype": "\ud800"})", "application/json");
  EXPECT_EQ(surrogate->status, 400);
  EXPECT_NE(error_of(surrogate).find("malformed JSON body"), std::string::npos) << error_of(surrogate);
  for (const auto* r : {&big, &long_id, &nul_csv, &binary_csv, &long_scan, &bad_utf8, &surrogate})
    for (const char ch : (*r)->body) EXPECT_TRUE(ch == '\n' || (ch >= 0x20 && ch < 0x7f)) << (*r)->body;

  // Nothing of it was stored, and what was is intact.
  auto plants = json::parse(c.Get("/api/plants")->body);
  ASSERT_EQ(plants.size(), 1u) << plants.dump();
  EXPECT_EQ(plants[0]["genotype"], "Williams 82");
  EXPECT_EQ(c.Get("/api/status")->status, 200);
}

}  // namespace
}  // namespace phenorig
