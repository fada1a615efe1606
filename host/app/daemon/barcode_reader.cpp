#include "barcode_reader.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace phenorig::daemon {

int OpenBarcodeDevice(const std::string& device) {
  const int fd = open(device.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return -1;
  if (isatty(fd)) {
    termios t{};
    if (tcgetattr(fd, &t) == 0) {
      cfmakeraw(&t);
      cfsetispeed(&t, B9600);
      cfsetospeed(&t, B9600);
      tcsetattr(fd, TCSANOW, &t);
    }
  }
  return fd;
}

Result<std::unique_ptr<BarcodeReader>> BarcodeReader::Start(const std::string& device, OnCode on_code, OnProblem on_problem) {
  std::unique_ptr<BarcodeReader> r(new BarcodeReader());
  r->device_ = device;
  r->fd_ = OpenBarcodeDevice(device);
  if (r->fd_ < 0) return Fail(ErrorCode::kConnection, "barcode reader " + device + ": " + std::strerror(errno));
  r->on_code_ = std::move(on_code);
  r->on_problem_ = std::move(on_problem);
  r->thread_ = std::thread([p = r.get()] { p->Loop(); });
  return r;
}

BarcodeReader::~BarcodeReader() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (fd_ >= 0) close(fd_);
}

void BarcodeReader::Loop() {
  std::string line;
  while (!stop_) {
    if (fd_ < 0) {  // unplugged: try again now and then
      std::this_thread::sleep_for(std::chrono::seconds(2));
      fd_ = OpenBarcodeDevice(device_);
      if (fd_ >= 0) on_problem_("barcode reader " + device_ + " is back");
      continue;
    }
    pollfd p{fd_, POLLIN, 0};
    const int rc = poll(&p, 1, 200);
    if (rc == 0) continue;
    char buf[256];
    const ssize_t n = rc > 0 && !(p.revents & (POLLERR | POLLNVAL)) ? read(fd_, buf, sizeof buf) : -1;
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
    if (n <= 0) {
      on_problem_("barcode reader " + device_ + " went away (" + (n < 0 ? std::strerror(errno) : "closed") + "); retrying");
      close(fd_);
      fd_ = -1;
      line.clear();
      continue;
    }
    for (ssize_t i = 0; i < n; ++i) {
      const char c = buf[i];
      if (c == '\r' || c == '\n') {
        if (!line.empty()) on_code_(line);
        line.clear();
      } else if (c >= 0x20 && c < 0x7f && line.size() < 128) {
        line += c;  // printable ASCII only: noise on the line never becomes a plant id
      }
    }
  }
}

}  // namespace phenorig::daemon
