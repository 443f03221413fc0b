#pragma once
// QEMU's virtual clock for `dss hil` (docs/hil.md, "QEMU time"): QEMU runs the firmware with
// `-icount shift=N` (one guest instruction = 2^N ns of virtual time, the firmware's TIMER0
// included) and a QMP socket. A thread asks QMP's query-replay for the instruction count every
// kPollUs, so the emulators and the command sender run on the firmware's own clock instead of the
// wall clock, however fast the host lets QEMU run. `-icount rr=record|replay,rrfile=FILE` goes on
// the same command line (qemu_args).
//
// The queries also keep QEMU's serial input moving: a CMSDK UART takes one byte at a time, and
// QEMU's main loop hands it the next byte only on its next pass. Without -icount the firmware's
// watchdog kicks (a virtual timer re-armed every superloop pass) wake the main loop; with -icount
// a virtual timer only kicks the vCPU, and the main loop sleeps until a file descriptor wakes it:
// each QMP query is such a wake-up, so kPollUs bounds the time per received byte.
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

namespace dss::tools {

struct QemuIcount {
  int shift = 3;           // 8 ns per instruction: about half the speed of this host's TCG
  std::string rr_mode;     // "", "record" or "replay"
  std::string rr_file;
  std::string qmp_socket;  // a unix socket path

  // The -icount, -qmp and -S arguments (QEMU starts paused: QemuClock::start lets it run).
  std::vector<std::string> qemu_args() const;
};

class QemuClock {
 public:
  QemuClock() = default;
  ~QemuClock();
  QemuClock(const QemuClock&) = delete;
  QemuClock& operator=(const QemuClock&) = delete;

  // Connects to QEMU's QMP socket (retrying while QEMU creates it, up to timeout_ms) and
  // negotiates capabilities. False with `error` set when QEMU never answers.
  bool connect(const std::string& socket_path, int shift, int timeout_ms, std::string& error);
  // Lets the paused guest run (QMP `cont`) and starts the polling thread.
  bool start(std::string& error);
  // Virtual time since QEMU started, in µs (instruction count × 2^shift ns) at the latest query.
  // Monotonic; once QEMU has gone, the last value.
  std::uint64_t now_us() const { return (icount_.load(std::memory_order_acquire) << shift_) / 1000u; }
  // QMP queries answered so far.
  std::uint64_t queries() const { return queries_.load(std::memory_order_relaxed); }

  // Period of the queries: 50 µs per received byte is ~15 ms for a 300-byte tracker reply.
  static constexpr int kPollUs = 50;

 private:
  void poll_loop();
  bool query_icount();
  bool execute(const std::string& command, std::string& reply);
  bool read_line(std::string& line);
  int fd_ = -1;
  int shift_ = 0;
  std::atomic<std::uint64_t> icount_{0}, queries_{0};
  std::atomic<bool> stop_{false};
  std::thread poller_;
  std::string buffer_;
};

}  // namespace dss::tools
