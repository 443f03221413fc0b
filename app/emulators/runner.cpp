#include "emulators/runner.hpp"

#include <chrono>
#include <thread>

#include "hal/posix/fd_port.hpp"

namespace dss::emu {

void Runner::step(std::uint64_t now_us) {
  std::uint8_t buf[256];
  for (int i = 0; i < 64; ++i) {
    const hal::IoResult r = port_.read(buf);
    if (!r.ok() || r.count == 0) break;
    bytes_in_ += r.count;
    for (std::size_t k = 0; k < r.count; ++k) device_.on_byte(buf[k], now_us);
  }
  device_.tick(now_us);
  while (tx_off_ >= tx_.size() && !device_.outbox.empty() && device_.outbox.front().due_us <= now_us) {
    PendingReply rep = std::move(device_.outbox.front());
    device_.outbox.pop_front();
    if (rep.reading) ++device_.readings_sent;
    if (faults_.disconnect_now()) {
      if (hang_up) hang_up();
      continue;
    }
    std::uint64_t delay = 0;
    tx_ = faults_.corrupt(rep.bytes, delay);
    tx_off_ = 0;
    tx_release_us_ = now_us + delay;
  }
  if (tx_off_ < tx_.size() && now_us >= tx_release_us_) {
    const std::size_t before = tx_off_;
    hal::write_pending(port_, tx_, tx_off_);
    bytes_out_ += tx_off_ - before;
  }
}

void Runner::run(const std::atomic<bool>& stop, std::uint64_t idle_sleep_us) {
  const hal::posix::PosixClock clock;
  while (!stop.load(std::memory_order_relaxed)) {
    step(clock.now_us());
    std::this_thread::sleep_for(std::chrono::microseconds(idle_sleep_us));
  }
}

}  // namespace dss::emu
