// A barcode reader: each code read tells the daemon which plant is on the table. Either on a
// serial line (USB-CDC or RS-232; the code, then CR or LF) or a keyboard wedge read through evdev
// (/dev/input/event*, grabbed so its key presses do not also reach a console). A reader that goes
// away is reopened every 2 s. barcode_decoder.hpp turns either's input into codes.
#pragma once
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "util/result.hpp"

namespace phenorig::daemon {

enum class ReaderKind { kAuto, kSerial, kKeyboard };
// "auto" (keyboard under /dev/input/, else serial), "serial", "keyboard".
std::optional<ReaderKind> ParseReaderKind(const std::string& name);

class BarcodeReader {
 public:
  using OnCode = std::function<void(const std::string& code)>;
  using OnProblem = std::function<void(const std::string& message)>;

  // Fails at once if the device cannot be opened now (a typo in its path should not wait).
  static Result<std::unique_ptr<BarcodeReader>> Start(const std::string& device, ReaderKind kind, OnCode on_code,
                                                      OnProblem on_problem);
  ~BarcodeReader();

 private:
  BarcodeReader() = default;
  void Loop();
  int Open() const;

  std::string device_;
  ReaderKind kind_ = ReaderKind::kSerial;
  int fd_ = -1;
  OnCode on_code_;
  OnProblem on_problem_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};


}  // namespace phenorig::daemon
