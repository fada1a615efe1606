#include "barcode_reader.hpp"

#include "barcode_decoder.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace phenorig::daemon {

std::optional<ReaderKind> ParseReaderKind(const std::string& name) {
  if (name == "auto") return ReaderKind::kAuto;
  if (name == "serial") return ReaderKind::kSerial;
  if (name == "keyboard") return ReaderKind::kKeyboard;
  return std::nullopt;
}

// Opens the device for reading: raw 9600 8N1 if it is a terminal; an evdev keyboard is grabbed
// (where the device allows it). -1 with errno on failure.
int BarcodeReader::Open() const {
  const int fd = open(device_.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return -1;
  if (kind_ == ReaderKind::kKeyboard) {
    (void)ioctl(fd, EVIOCGRAB, 1);  // fails harmlessly on a FIFO, or if another program grabbed it
  } else if (isatty(fd)) {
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

Result<std::unique_ptr<BarcodeReader>> BarcodeReader::Start(const std::string& device, ReaderKind kind, OnCode on_code,
                                                             OnProblem on_problem) {
  std::unique_ptr<BarcodeReader> r(new BarcodeReader());
  r->device_ = device;
  r->kind_ = kind != ReaderKind::kAuto ? kind : device.rfind("/dev/input/", 0) == 0 ? ReaderKind::kKeyboard : ReaderKind::kSerial;
  r->fd_ = r->Open();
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
  CodeAssembler serial;
  KeyboardDecoder keyboard;
  std::string pending;  // a partial input_event (a FIFO or a slow read can split one)
  while (!stop_) {
    if (fd_ < 0) {  // unplugged: try again now and then
      std::this_thread::sleep_for(std::chrono::seconds(2));
      fd_ = Open();
      if (fd_ >= 0) on_problem_("barcode reader " + device_ + " is back");
      continue;
    }
    pollfd p{fd_, POLLIN, 0};
    const int rc = poll(&p, 1, 200);
    if (rc == 0) continue;
    char buf[sizeof(input_event) * 64];
    const ssize_t n = rc > 0 && !(p.revents & (POLLERR | POLLNVAL)) ? read(fd_, buf, sizeof buf) : -1;
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
    if (n <= 0) {
      on_problem_("barcode reader " + device_ + " went away (" + (n < 0 ? std::strerror(errno) : "closed") + "); retrying");
      close(fd_);
      fd_ = -1;
      serial.Reset();
      keyboard.Reset();
      pending.clear();
      continue;
    }
    if (kind_ == ReaderKind::kSerial) {
      for (ssize_t i = 0; i < n; ++i)
        if (auto code = serial.Feed(buf[i])) on_code_(*code);
      continue;
    }
    pending.append(buf, static_cast<size_t>(n));
    size_t used = 0;
    for (; used + sizeof(input_event) <= pending.size(); used += sizeof(input_event)) {
      input_event e;
      std::memcpy(&e, pending.data() + used, sizeof e);
      if (auto code = keyboard.Feed(e)) on_code_(*code);
    }
    pending.erase(0, used);
  }
}

}  // namespace phenorig::daemon
