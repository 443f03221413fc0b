#include "hal/posix/tcp_port.hpp"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>

namespace dss::hal::posix {

namespace {
void set_nodelay(int fd) {
  int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}
}  // namespace

// ---- client ----

IoStatus TcpClientPort::open(const std::string& host, std::uint16_t port) {
  host_ = host;
  port_ = port;
  if (!connect_now()) return IoStatus::kDisconnected;
  // Wait a bounded moment for the loopback handshake so that a wrong port is reported at once.
  pollfd p{fd(), POLLOUT, 0};
  if (::poll(&p, 1, 500) <= 0 || !connected()) {
    close();
    return IoStatus::kDisconnected;
  }
  return IoStatus::kOk;
}

bool TcpClientPort::connect_now() {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const std::string service = std::to_string(port_);
  if (::getaddrinfo(host_.c_str(), service.c_str(), &hints, &res) != 0 || res == nullptr) return false;
  const int fd = ::socket(res->ai_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    ::freeaddrinfo(res);
    return false;
  }
  const int rc = ::connect(fd, res->ai_addr, res->ai_addrlen);
  ::freeaddrinfo(res);
  if (rc != 0 && errno != EINPROGRESS) {
    ::close(fd);
    return false;
  }
  set_nodelay(fd);
  adopt(fd);
  connecting_ = rc != 0;
  return true;
}

bool TcpClientPort::connected() {
  if (!connecting_) return true;
  int err = 0;
  socklen_t len = sizeof err;
  pollfd p{fd(), POLLOUT, 0};
  if (::poll(&p, 1, 0) <= 0) return false;  // still in progress
  if (::getsockopt(fd(), SOL_SOCKET, SO_ERROR, &err, &len) != 0 || err != 0) {
    close();
    return false;
  }
  connecting_ = false;
  return true;
}

bool TcpClientPort::try_reopen() {
  if (host_.empty()) return false;
  const std::uint64_t now = PosixClock{}.now_us();
  if (last_attempt_us_ != 0 && now - last_attempt_us_ < reconnect_interval_us) return false;
  last_attempt_us_ = now;
  if (!connect_now()) return false;
  ++reconnects_;
  return true;
}

IoResult TcpClientPort::read(std::span<std::uint8_t> rx) {
  if (is_open() && !connected()) return {is_open() ? IoStatus::kNoData : IoStatus::kDisconnected, 0};
  return FdPort::read(rx);
}

IoResult TcpClientPort::write(std::span<const std::uint8_t> tx) {
  if (is_open() && !connected()) return {is_open() ? IoStatus::kWouldBlock : IoStatus::kDisconnected, 0};
  return FdPort::write(tx);
}

// ---- server ----

TcpServerPort::~TcpServerPort() {
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

IoStatus TcpServerPort::listen(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return IoStatus::kError;
  int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(port);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(fd, 1) != 0) {
    ::close(fd);
    return IoStatus::kError;
  }
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  bound_port_ = ntohs(a.sin_port);
  listen_fd_ = fd;
  return IoStatus::kOk;
}

void TcpServerPort::accept_pending() {
  if (is_open() || listen_fd_ < 0) return;
  const int c = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
  if (c >= 0) {
    set_nodelay(c);
    adopt(c);
  }
}

IoResult TcpServerPort::read(std::span<std::uint8_t> rx) {
  accept_pending();
  if (!is_open()) return {IoStatus::kNoData, 0};
  return FdPort::read(rx);
}

IoResult TcpServerPort::write(std::span<const std::uint8_t> tx) {
  accept_pending();
  if (!is_open()) return {IoStatus::kWouldBlock, 0};
  return FdPort::write(tx);
}

}  // namespace dss::hal::posix
