#include "tools/qemu_clock.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <cerrno>
#include <nlohmann/json.hpp>

namespace dss::tools {

namespace {
// A QMP reply that takes longer than this is a QEMU that stopped answering.
constexpr int kReplyTimeoutMs = 10'000;
}  // namespace

std::vector<std::string> QemuIcount::qemu_args() const {
  // sleep=on (QEMU's default): the firmware never sleeps (it polls), so its clock follows the
  // instruction count either way, and record mode delivers recorded serial input only where it
  // accounts sleeping time (icount_account_warp_timer returns early with sleep=off: no input at
  // all). align=off: no throttling to the wall clock.
  std::string icount = "shift=" + std::to_string(shift) + ",align=off,sleep=on";
  if (!rr_mode.empty()) icount += ",rr=" + rr_mode + ",rrfile=" + rr_file;
  return {"-icount", icount, "-qmp", "unix:" + qmp_socket + ",server=on,wait=off", "-S"};
}

QemuClock::~QemuClock() {
  stop_.store(true);
  if (poller_.joinable()) poller_.join();
  if (fd_ >= 0) ::close(fd_);
}

bool QemuClock::connect(const std::string& socket_path, int shift, int timeout_ms, std::string& error) {
  shift_ = shift;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (socket_path.size() >= sizeof addr.sun_path) {
    error = "QMP socket path too long: " + socket_path;
    return false;
  }
  std::memcpy(addr.sun_path, socket_path.c_str(), socket_path.size() + 1);
  for (int waited = 0;; waited += 20) {
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ >= 0 && ::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0) break;
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    if (waited >= timeout_ms) {
      error = "QEMU's QMP socket " + socket_path + " did not open: " + std::strerror(errno);
      return false;
    }
    ::usleep(20'000);
  }
  std::string greeting, reply;
  if (!read_line(greeting) || !execute(R"({"execute":"qmp_capabilities"})", reply)) {
    error = "QEMU's QMP socket did not answer";
    return false;
  }
  return true;
}

bool QemuClock::start(std::string& error) {
  std::string reply;
  if (!execute(R"({"execute":"cont"})", reply)) {
    error = "QMP cont failed: " + reply;
    return false;
  }
  query_icount();
  poller_ = std::thread([this] { poll_loop(); });
  return true;
}

bool QemuClock::query_icount() {
  std::string reply;
  if (!execute(R"({"execute":"query-replay"})", reply)) return false;
  const auto j = nlohmann::json::parse(reply, nullptr, false);
  if (!j.is_object() || !j.contains("return") || !j["return"].contains("icount")) return false;
  const auto n = j["return"]["icount"].get<std::uint64_t>();
  if (n > icount_.load(std::memory_order_relaxed)) icount_.store(n, std::memory_order_release);
  queries_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

void QemuClock::poll_loop() {
  while (!stop_.load(std::memory_order_relaxed) && query_icount()) ::usleep(kPollUs);
}

bool QemuClock::execute(const std::string& command, std::string& reply) {
  if (fd_ < 0) return false;
  const std::string line = command + "\n";
  if (::send(fd_, line.data(), line.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(line.size())) return false;
  // Skip asynchronous events ({"event": ...}) until the command's own reply.
  for (;;) {
    if (!read_line(reply)) return false;
    if (reply.find("\"event\"") == std::string::npos) return reply.find("\"return\"") != std::string::npos;
  }
}

bool QemuClock::read_line(std::string& line) {
  for (;;) {
    const auto nl = buffer_.find('\n');
    if (nl != std::string::npos) {
      line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      return true;
    }
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, kReplyTimeoutMs) <= 0) return false;
    char buf[4096];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n <= 0) return false;
    buffer_.append(buf, static_cast<std::size_t>(n));
  }
}

}  // namespace dss::tools
