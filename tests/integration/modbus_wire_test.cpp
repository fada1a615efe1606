// Raw bytes on the wire to turntable-sim's Modbus TCP server (libmodbus plus the firmware core):
// the exact bytes of exception responses, and frames that lie about their length, which must
// never hang or crash the server for the next client.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <vector>

#include "child_process.hpp"

namespace {

using Bytes = std::vector<uint8_t>;

class Socket {
 public:
  explicit Socket(int port) {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    timeval tv{2, 0};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  }
  ~Socket() { close(fd_); }
  bool connected() const { return connected_; }
  void Send(const Bytes& b) { ASSERT_EQ(send(fd_, b.data(), b.size(), 0), static_cast<ssize_t>(b.size())); }
  // Reads one MBAP-framed answer (empty on timeout or close).
  Bytes Receive() {
    Bytes header(7);
    if (!ReadExactly(header.data(), 7)) return {};
    const size_t rest = ((header[4] << 8) | header[5]) - 1;
    Bytes body(rest);
    if (!ReadExactly(body.data(), rest)) return {};
    header.insert(header.end(), body.begin(), body.end());
    return header;
  }

 private:
  bool ReadExactly(uint8_t* p, size_t n) {
    while (n > 0) {
      const ssize_t got = recv(fd_, p, n, 0);
      if (got <= 0) return false;
      p += got;
      n -= static_cast<size_t>(got);
    }
    return true;
  }
  int fd_;
  bool connected_ = false;
};

TEST(ModbusWire, ExceptionResponsesAreExactBytes) {
  phenorig::testing::TurntableSim sim;
  Socket s(sim.port());
  ASSERT_TRUE(s.connected());
  // Read HR 256, one register: illegal data address.
  s.Send({0x12, 0x34, 0, 0, 0, 6, 1, 0x03, 0x01, 0x00, 0x00, 0x01});
  EXPECT_EQ(s.Receive(), (Bytes{0x12, 0x34, 0, 0, 0, 3, 1, 0x83, 0x02}));
  // Write SPEED_MRPM = 9999: illegal data value.
  s.Send({0x12, 0x35, 0, 0, 0, 6, 1, 0x06, 0x00, 0x01, 0x27, 0x0F});
  EXPECT_EQ(s.Receive(), (Bytes{0x12, 0x35, 0, 0, 0, 3, 1, 0x86, 0x03}));
  // Goto before homing: refused in this state (exception 6).
  s.Send({0x12, 0x36, 0, 0, 0, 6, 1, 0x06, 0x00, 0x00, 0x00, 0x02});
  EXPECT_EQ(s.Receive(), (Bytes{0x12, 0x36, 0, 0, 0, 3, 1, 0x86, 0x06}));
  // A unit id that is not ours: gateway target failed to respond (exception 11).
  s.Send({0x12, 0x37, 0, 0, 0, 6, 9, 0x04, 0x00, 0x00, 0x00, 0x01});
  EXPECT_EQ(s.Receive(), (Bytes{0x12, 0x37, 0, 0, 0, 3, 9, 0x84, 0x0B}));
  // And a good read still works on the same connection.
  s.Send({0x12, 0x38, 0, 0, 0, 6, 1, 0x04, 0x00, 0x00, 0x00, 0x01});
  EXPECT_EQ(s.Receive(), (Bytes{0x12, 0x38, 0, 0, 0, 5, 1, 0x04, 0x02, 0x50, 0x52}));
}

TEST(ModbusWire, FramesThatLieAboutTheirLengthNeverStopTheServer) {
  phenorig::testing::TurntableSim sim;
  {
    // The MBAP header promises 250 bytes, the sender delivers 4 and hangs up.
    Socket s(sim.port());
    s.Send({0, 1, 0, 0, 0, 250, 1, 0x10, 0x00, 0x01});
  }
  {
    // A byte count that disagrees with the register count.
    Socket s(sim.port());
    s.Send({0, 2, 0, 0, 0, 9, 1, 0x10, 0x00, 0x01, 0x00, 0x02, 0x02, 0x05, 0xDC});
    const Bytes r = s.Receive();
    if (!r.empty()) EXPECT_EQ(r[7], 0x90) << "an answer, if any, is an exception";
  }
  {
    // Pure garbage, then close.
    Socket s(sim.port());
    s.Send({0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF});
  }
  Socket good(sim.port());
  ASSERT_TRUE(good.connected());
  good.Send({0x00, 0x09, 0, 0, 0, 6, 1, 0x04, 0x00, 0x00, 0x00, 0x01});
  EXPECT_EQ(good.Receive(), (Bytes{0x00, 0x09, 0, 0, 0, 5, 1, 0x04, 0x02, 0x50, 0x52}));
}

}  // namespace
