#pragma once
// Serial byte streams over TCP (loopback), for emulators and `dss probe tcp:HOST:PORT`:
//  - TcpClientPort connects to host:port; on a reset or close it reports kDisconnected and
//    reconnects (non-blocking attempts, at most every reconnect_interval_us).
//  - TcpServerPort listens on a port (0: any free one, see port()) and serves one client at a
//    time; read/write report kNoData / kWouldBlock while nobody is connected, and kDisconnected
//    once when a client goes away.
// Line settings are accepted and ignored (a socket has no baud).
#include <cstdint>
#include <string>

#include "hal/posix/fd_port.hpp"

namespace dss::hal::posix {

class TcpClientPort final : public FdPort {
 public:
  IoStatus open(const std::string& host, std::uint16_t port);
  IoStatus configure(const LineSettings&) { return IoStatus::kOk; }
  IoResult read(std::span<std::uint8_t> rx);
  IoResult write(std::span<const std::uint8_t> tx);
  using FdPort::discard_input;
  std::uint64_t reconnect_interval_us = 100'000;
  std::uint32_t reconnects() const { return reconnects_; }

 private:
  bool try_reopen() override;
  bool connect_now();
  bool connected();
  std::string host_;
  std::uint16_t port_ = 0;
  bool connecting_ = false;
  std::uint64_t last_attempt_us_ = 0;
  std::uint32_t reconnects_ = 0;
};
static_assert(SerialPort<TcpClientPort>);

class TcpServerPort final : public FdPort {
 public:
  ~TcpServerPort();
  // Binds 127.0.0.1:port (0 picks a free port).
  IoStatus listen(std::uint16_t port);
  std::uint16_t port() const { return bound_port_; }
  IoStatus configure(const LineSettings&) { return IoStatus::kOk; }
  IoResult read(std::span<std::uint8_t> rx);
  IoResult write(std::span<const std::uint8_t> tx);
  using FdPort::discard_input;
  bool has_client() const { return is_open(); }
  // Drops the current client (fault injection: a disconnect).
  void drop_client() { close(); }

 private:
  void accept_pending();
  int listen_fd_ = -1;
  std::uint16_t bound_port_ = 0;
};
static_assert(SerialPort<TcpServerPort>);

}  // namespace dss::hal::posix
