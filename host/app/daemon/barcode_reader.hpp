// A barcode reader on a serial line (USB-CDC or RS-232 scanners; most send the code and CR or
// LF): each code read tells the daemon which plant is on the table. A reader that goes away is
// reopened every 2 s. (Keyboard-wedge readers can be switched to serial mode on most models.)
#pragma once
#include <atomic>
#include <functional>
#include <string>
#include <thread>

#include "util/result.hpp"

namespace phenorig::daemon {

class BarcodeReader {
 public:
  using OnCode = std::function<void(const std::string& code)>;
  using OnProblem = std::function<void(const std::string& message)>;

  // Fails at once if the device cannot be opened now (a typo in its path should not wait).
  static Result<std::unique_ptr<BarcodeReader>> Start(const std::string& device, OnCode on_code, OnProblem on_problem);
  ~BarcodeReader();

 private:
  BarcodeReader() = default;
  void Loop();

  std::string device_;
  int fd_ = -1;
  OnCode on_code_;
  OnProblem on_problem_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// Opens the device for reading, raw 9600 8N1 if it is a terminal; -1 with errno on failure.
int OpenBarcodeDevice(const std::string& device);

}  // namespace phenorig::daemon
