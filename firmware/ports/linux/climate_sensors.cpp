#include "climate_sensors.hpp"

#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

namespace phenorig::fw::linux_port {

std::optional<int32_t> ParseW1Slave(std::string_view text) {
  const size_t eol = text.find('\n');
  if (eol == std::string_view::npos) return std::nullopt;
  std::string_view crc_line = text.substr(0, eol);
  while (!crc_line.empty() && (crc_line.back() == ' ' || crc_line.back() == '\r')) crc_line.remove_suffix(1);
  if (crc_line.size() < 3 || crc_line.substr(crc_line.size() - 3) != "YES") return std::nullopt;
  const size_t t = text.find("t=", eol);
  if (t == std::string_view::npos) return std::nullopt;
  int32_t milli = 0;
  const char* first = text.data() + t + 2;
  const char* last = text.data() + text.size();
  const auto [end, ec] = std::from_chars(first, last, milli);
  if (ec != std::errc() || end == first) return std::nullopt;
  if (milli == 85000) return std::nullopt;  // the power-on value, not a measurement
  return milli;
}

uint8_t Sht3xCrc(uint8_t msb, uint8_t lsb) {
  uint8_t crc = 0xFF;
  for (uint8_t byte : {msb, lsb}) {
    crc ^= byte;
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 0x80) ? static_cast<uint8_t>((crc << 1) ^ 0x31) : static_cast<uint8_t>(crc << 1);
  }
  return crc;
}

hal::ClimateReading DecodeSht3x(const uint8_t b[6]) {
  hal::ClimateReading r;
  r.temperature = hal::SensorStatus::kFault;
  r.humidity = hal::SensorStatus::kFault;
  if (Sht3xCrc(b[0], b[1]) == b[2]) {
    const double t = -45 + 175.0 * ((b[0] << 8) | b[1]) / 65535.0;
    r.temperature = hal::SensorStatus::kOk;
    r.temperature_cdeg = static_cast<int16_t>(std::lround(t * 100));
  }
  if (Sht3xCrc(b[3], b[4]) == b[5]) {
    const double rh = 100.0 * ((b[3] << 8) | b[4]) / 65535.0;
    r.humidity = hal::SensorStatus::kOk;
    r.humidity_cpct = static_cast<uint16_t>(std::lround(rh * 100));
  }
  return r;
}

PolledClimate::PolledClimate(std::function<hal::ClimateReading()> read_once, double period_s)
    : read_once_(std::move(read_once)), period_s_(period_s) {
  PollNow();
  thread_ = std::thread([this] {
    while (!stop_) {
      for (double waited = 0; waited < period_s_ && !stop_; waited += 0.1) std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (!stop_) PollNow();
    }
  });
}

PolledClimate::~PolledClimate() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void PolledClimate::PollNow() {
  const hal::ClimateReading r = read_once_();
  std::lock_guard<std::mutex> lock(mutex_);
  latest_ = r;
}

hal::ClimateReading PolledClimate::Read() {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

std::function<hal::ClimateReading()> ClimateReader(const ClimateConfig& c) {
  if (c.sensor == "ds18b20") {
    const std::string file = c.device + "/w1_slave";
    return [file] {
      hal::ClimateReading r;
      r.temperature = hal::SensorStatus::kFault;  // configured: unreadable is a fault
      std::ifstream in(file);
      std::stringstream text;
      text << in.rdbuf();
      if (const auto milli = in ? ParseW1Slave(text.str()) : std::nullopt) {
        r.temperature = hal::SensorStatus::kOk;
        r.temperature_cdeg = static_cast<int16_t>(std::lround(*milli / 10.0));
      }
      return r;  // a DS18B20 has no humidity: absent
    };
  }
  if (c.sensor == "sht3x") {
    const std::string device = c.device;
    const int address = c.address;
    return [device, address] {
      hal::ClimateReading fault;
      fault.temperature = fault.humidity = hal::SensorStatus::kFault;
      const int fd = open(device.c_str(), O_RDWR | O_CLOEXEC);
      if (fd < 0) return fault;
      const uint8_t command[2] = {0x24, 0x00};  // single shot, high repeatability, no clock stretching
      uint8_t bytes[6] = {};
      const bool ok = ioctl(fd, I2C_SLAVE, address) == 0 && write(fd, command, 2) == 2 &&
                      (std::this_thread::sleep_for(std::chrono::milliseconds(16)), read(fd, bytes, 6) == 6);
      close(fd);
      return ok ? DecodeSht3x(bytes) : fault;
    };
  }
  return nullptr;
}

}  // namespace phenorig::fw::linux_port
