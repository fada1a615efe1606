#include "modbus_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/select.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace phenorig::fw {

tl::expected<void, std::string> ParseHostPort(const std::string& text, ServerOptions& opts) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    return tl::unexpected("expected HOST:PORT, got '" + text + "'");
  const std::string port = text.substr(colon + 1);
  if (!std::all_of(port.begin(), port.end(), ::isdigit) || port.size() > 5 || std::stoi(port) > 65535)
    return tl::unexpected("port '" + port + "' in '" + text + "' is not a number from 0 to 65535");
  opts.tcp_host = text.substr(0, colon);
  opts.tcp_port = std::stoi(port);
  return {};
}

ModbusServer::ModbusServer(const ServerOptions& options, RegisterBank& bank, Controller& controller, Clock clock)
    : options_(options), bank_(bank), controller_(controller), slave_(bank, controller), clock_(std::move(clock)) {
  // libmodbus serves straight from the bank's arrays: no copy to keep in step.
  mapping_.nb_bits = RegisterBank::kCoils;
  mapping_.tab_bits = bank.Bits(reg::Space::CO);
  mapping_.nb_input_bits = RegisterBank::kDiscreteInputs;
  mapping_.tab_input_bits = bank.Bits(reg::Space::DI);
  mapping_.nb_input_registers = RegisterBank::kInputRegisters;
  mapping_.tab_input_registers = bank.Words(reg::Space::IR);
  mapping_.nb_registers = RegisterBank::kHoldingRegisters;
  mapping_.tab_registers = bank.Words(reg::Space::HR);
}

ModbusServer::~ModbusServer() {
  for (int fd : clients_) close(fd);
  if (listen_fd_ >= 0) close(listen_fd_);
  if (ctx_ != nullptr) {
    if (!tcp()) modbus_close(ctx_);
    modbus_free(ctx_);
  }
}

tl::expected<std::unique_ptr<ModbusServer>, std::string> ModbusServer::Open(const ServerOptions& options,
                                                                          RegisterBank& bank,
                                                                          Controller& controller, Clock clock) {
  std::unique_ptr<ModbusServer> s(new ModbusServer(options, bank, controller, std::move(clock)));
  if (s->tcp()) {
    s->ctx_ = modbus_new_tcp(options.tcp_host.c_str(), options.tcp_port);
    if (s->ctx_ == nullptr) return tl::unexpected(std::string("cannot create Modbus TCP context: ") + modbus_strerror(errno));
    s->listen_fd_ = modbus_tcp_listen(s->ctx_, 8);
    if (s->listen_fd_ < 0)
      return tl::unexpected("cannot listen on " + options.tcp_host + ":" + std::to_string(options.tcp_port) + ": " +
                            modbus_strerror(errno));
    sockaddr_in addr{};
    socklen_t len = sizeof addr;
    getsockname(s->listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
    s->bound_port_ = ntohs(addr.sin_port);
  } else {
    s->ctx_ = modbus_new_rtu(options.rtu_device.c_str(), options.baud, options.parity, 8, options.stop_bits);
    if (s->ctx_ == nullptr)
      return tl::unexpected("invalid RTU settings for " + options.rtu_device + " (baud " +
                            std::to_string(options.baud) + ", parity " + options.parity + ")");
    modbus_set_slave(s->ctx_, options.unit_id);
    if (modbus_connect(s->ctx_) != 0)
      return tl::unexpected("cannot open serial device " + options.rtu_device + ": " + modbus_strerror(errno));
  }
  // Once a frame has begun, its remaining bytes must follow promptly; a sender that stalls
  // mid-frame is dropped after this long instead of holding the server.
  modbus_set_byte_timeout(s->ctx_, 0, 50'000);
  return s;
}

std::string ModbusServer::Describe() const {
  if (tcp()) return "Modbus TCP " + options_.tcp_host + ":" + std::to_string(bound_port_);
  return "Modbus RTU " + options_.rtu_device + " " + std::to_string(options_.baud) + " 8" + options_.parity +
         std::to_string(options_.stop_bits);
}

void ModbusServer::SetLinkDown(bool down) {
  link_down_ = down;
  if (down) {
    for (int fd : clients_) close(fd);
    clients_.clear();
  }
}

void ModbusServer::CloseClient(int fd) {
  close(fd);
  clients_.erase(std::remove(clients_.begin(), clients_.end(), fd), clients_.end());
}

void ModbusServer::Poll(int timeout_us) {
  fd_set set;
  FD_ZERO(&set);
  int max_fd = -1;
  auto add = [&](int fd) {
    FD_SET(fd, &set);
    max_fd = std::max(max_fd, fd);
  };
  if (tcp()) {
    add(listen_fd_);
    for (int fd : clients_) add(fd);
  } else {
    add(modbus_get_socket(ctx_));
  }
  timeval tv{timeout_us / 1'000'000, timeout_us % 1'000'000};
  if (select(max_fd + 1, &set, nullptr, nullptr, &tv) <= 0) return;

  if (!tcp()) {
    ServeOne(modbus_get_socket(ctx_));
    return;
  }
  if (FD_ISSET(listen_fd_, &set)) {
    const int fd = accept(listen_fd_, nullptr, nullptr);
    if (fd >= 0) {
      if (link_down_) close(fd);
      else clients_.push_back(fd);
    }
  }
  const std::vector<int> ready = clients_;
  for (int fd : ready)
    if (FD_ISSET(fd, &set)) ServeOne(fd);
}

void ModbusServer::ServeOne(int fd) {
  uint8_t query[MODBUS_TCP_MAX_ADU_LENGTH];
  modbus_set_socket(ctx_, fd);
  const int rc = modbus_receive(ctx_, query);
  if (rc < 0) {
    // TCP: the peer closed or sent garbage we cannot frame; RTU: a bad CRC or a partial frame,
    // which libmodbus has already flushed. Either way nothing is answered.
    if (tcp()) CloseClient(fd);
    return;
  }
  if (rc == 0 || link_down_) return;  // RTU frame for another unit, or the link is "cut"
  const int header = modbus_get_header_length(ctx_);
  const int checksum = tcp() ? 0 : 2;
  const uint8_t* pdu = query + header;
  const size_t pdu_length = static_cast<size_t>(rc - header - checksum);
  if (tcp()) {
    const uint8_t unit = query[header - 1];
    // 0xFF and 0 are the usual "the device itself" ids on TCP; any other unit is not behind us.
    if (unit != options_.unit_id && unit != 0xFF && unit != 0) {
      modbus_reply_exception(ctx_, query, MODBUS_EXCEPTION_GATEWAY_TARGET);
      return;
    }
  }
  std::unique_lock<std::mutex> guard;
  if (lock_ != nullptr) guard = std::unique_lock<std::mutex>(*lock_);
  controller_.NoteTraffic(clock_());
  ++requests_;
  const Status status = slave_.Check(pdu, pdu_length);
  if (status != Status::kOk) {
    modbus_reply_exception(ctx_, query, static_cast<unsigned>(status));
    return;
  }
  slave_.BeforeReply();
  modbus_reply(ctx_, query, rc, &mapping_);
  slave_.AfterWrites(pdu, pdu_length);
}

}  // namespace phenorig::fw
