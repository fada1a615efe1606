// Serves the controller's register bank over Modbus TCP or RTU with libmodbus. Shared by the
// sim and Linux ports; the MCU port has its own RTU framing around ModbusSlave::Handle().
#pragma once
#include <modbus/modbus.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <tl/expected.hpp>

#include "core/controller.hpp"
#include "core/modbus_slave.hpp"
#include "core/register_bank.hpp"

namespace phenorig::fw {

struct ServerOptions {
  std::string tcp_host;  // TCP when set ...
  int tcp_port = 502;
  std::string rtu_device;  // ... RTU on this serial device otherwise
  int baud = 19200;
  char parity = 'E';  // Modbus RTU's default frame is 8E1
  int stop_bits = 1;
  int unit_id = 1;
};

// Parses "HOST:PORT" into opts.tcp_host/tcp_port. Returns an error message when malformed.
tl::expected<void, std::string> ParseHostPort(const std::string& text, ServerOptions& opts);

class ModbusServer {
 public:
  using Clock = std::function<uint64_t()>;

  static tl::expected<std::unique_ptr<ModbusServer>, std::string> Open(const ServerOptions& options,
                                                                     RegisterBank& bank, Controller& controller,
                                                                     Clock clock);
  ~ModbusServer();
  ModbusServer(const ModbusServer&) = delete;
  ModbusServer& operator=(const ModbusServer&) = delete;

  // Waits up to timeout_us for traffic and serves every complete request that arrived.
  void Poll(int timeout_us);
  // Serve from another thread than the control loop: the lock is held while a request touches
  // the bank and the controller, never while waiting for bytes (a slow RTU frame takes 100 ms).
  void SetLock(std::mutex* lock) { lock_ = lock; }
  // Fault injection: a dropped link closes every connection and ignores all traffic until restored.
  void SetLinkDown(bool down);
  bool link_down() const { return link_down_; }
  uint64_t requests_served() const { return requests_; }
  // The address actually bound (useful with port 0).
  int bound_port() const { return bound_port_; }
  std::string Describe() const;

 private:
  ModbusServer(const ServerOptions& options, RegisterBank& bank, Controller& controller, Clock clock);
  void ServeOne(int fd);
  void CloseClient(int fd);
  bool tcp() const { return !options_.tcp_host.empty(); }

  ServerOptions options_;
  RegisterBank& bank_;
  Controller& controller_;
  ModbusSlave slave_;
  Clock clock_;
  modbus_t* ctx_ = nullptr;
  modbus_mapping_t mapping_{};
  int listen_fd_ = -1;
  int bound_port_ = 0;
  std::vector<int> clients_;
  bool link_down_ = false;
  uint64_t requests_ = 0;
  std::mutex* lock_ = nullptr;
};

}  // namespace phenorig::fw
