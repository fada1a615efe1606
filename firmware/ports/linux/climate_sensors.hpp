// Air sensors for the Linux port: a DS18B20 through the kernel's 1-wire sysfs (w1_slave: a CRC
// line ending YES or NO, then t= in millidegrees), or a Sensirion SHT3x over /dev/i2c-N (single
// shot, high repeatability: 0x24 0x00, 15 ms, six bytes with a CRC-8 after each word). A slow
// bus is read on a thread of its own every period_s; the controller's Read() takes the latest
// reading at once. A configured sensor that cannot be read reads fault, never absent.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include "hal/hal.hpp"

namespace phenorig::fw::linux_port {

struct ClimateConfig {
  std::string sensor = "none";  // none, ds18b20 or sht3x
  std::string device;           // ds18b20: its sysfs folder (/sys/bus/w1/devices/28-...); sht3x: /dev/i2c-N
  int address = 0x44;           // sht3x: 0x44 (ADDR low) or 0x45
  double period_s = 10;
};

// The kernel's w1_slave text: millidegrees when the CRC line says YES; nullopt otherwise (a bad
// CRC, a bus error, the 85 C a DS18B20 reads before its first conversion).
std::optional<int32_t> ParseW1Slave(std::string_view text);
// Sensirion's CRC-8 (polynomial 0x31, initial 0xFF) over two bytes.
uint8_t Sht3xCrc(uint8_t msb, uint8_t lsb);
// Six bytes of an SHT3x measurement to a reading; temperature and humidity fault on a bad CRC.
hal::ClimateReading DecodeSht3x(const uint8_t bytes[6]);

class PolledClimate : public hal::ClimateSensor {
 public:
  // read_once does the slow read; it runs on the poller's thread every period_s.
  PolledClimate(std::function<hal::ClimateReading()> read_once, double period_s);
  ~PolledClimate();
  hal::ClimateReading Read() override;
  void PollNow();  // one read on the caller's thread (tests; the first reading at start)

 private:
  std::function<hal::ClimateReading()> read_once_;
  double period_s_;
  std::mutex mutex_;
  hal::ClimateReading latest_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// The configured sensor's one-shot read; nullptr for "none" (the controller reports absent).
std::function<hal::ClimateReading()> ClimateReader(const ClimateConfig& config);

}  // namespace phenorig::fw::linux_port
