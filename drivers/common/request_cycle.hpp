#pragma once
// One polled request at a time, with a deadline per attempt and bounded retries: the part the
// sensor drivers share. A request starts every period_us (counted in requests); each attempt has
// timeout_us; a failed attempt (timeout, NAK, a reply that fails its checks) is retried at most
// max_retries times, and then the reading is reported lost. It does no I/O and never blocks: the
// driver writes its request while sending(), reads replies while awaiting(), and tells the cycle
// what happened. The accounting the drivers' tests rely on holds by construction:
//   requests == delivered + lost + (busy() ? 1 : 0).
#include <cstdint>

namespace dss::drivers {

struct RequestTiming {
  std::uint64_t period_us = 0;
  std::uint64_t timeout_us = 0;
  std::uint8_t max_retries = 0;
};

// What fail() did with the current attempt.
enum class AttemptOutcome : std::uint8_t {
  kRetry,    // a retry is armed: send the same request again from its first byte
  kLost,     // no retries left: the reading is lost (counted), the cycle is idle
  kIgnored,  // nothing was in flight (idle): nothing changed
};

struct RequestCounters {
  std::uint32_t requests = 0;   // readings asked for
  std::uint32_t delivered = 0;  // readings delivered intact
  std::uint32_t lost = 0;       // readings given up after the retries
  std::uint32_t retries = 0;
  std::uint32_t timeouts = 0;
};

class RequestCycle {
 public:
  bool idle() const { return phase_ == Phase::kIdle; }
  bool sending() const { return phase_ == Phase::kSending; }
  bool awaiting() const { return phase_ == Phase::kAwaiting; }
  bool busy() const { return !idle(); }
  const RequestCounters& counters() const { return counters_; }

  // The next request may start at now_us (e.g. once a sensor's start-up sequence is done).
  void schedule_now(std::uint64_t now_us) { next_request_us_ = now_us; }

  // Idle and the period has come: starts a request and returns true; the driver then loads the
  // request's bytes and writes them while sending().
  bool start_if_due(std::uint64_t now_us, const RequestTiming& t) {
    if (!idle() || now_us < next_request_us_) return false;
    ++counters_.requests;
    attempts_ = 0;
    request_start_us_ = now_us;
    deadline_us_ = now_us + t.timeout_us;
    phase_ = Phase::kSending;
    return true;
  }

  // The whole request is on the wire: wait for the reply.
  void sent() {
    if (sending()) phase_ = Phase::kAwaiting;
  }

  // True (and counted) when the current attempt's deadline has passed; the driver then calls fail().
  bool time_out(std::uint64_t now_us) {
    if (idle() || now_us < deadline_us_) return false;
    ++counters_.timeouts;
    return true;
  }

  // The current attempt failed (timeout, NAK, a reply that fails its checks).
  AttemptOutcome fail(std::uint64_t now_us, const RequestTiming& t) {
    if (idle()) return AttemptOutcome::kIgnored;
    if (attempts_ < t.max_retries) {
      ++attempts_;
      ++counters_.retries;
      deadline_us_ = now_us + t.timeout_us;
      phase_ = Phase::kSending;
      return AttemptOutcome::kRetry;
    }
    ++counters_.lost;
    end(now_us, t);
    return AttemptOutcome::kLost;
  }

  // The reply was good: idle, the next request one period after this one started.
  void deliver(std::uint64_t now_us, const RequestTiming& t) {
    if (idle()) return;
    ++counters_.delivered;
    end(now_us, t);
  }

 private:
  enum class Phase : std::uint8_t { kIdle, kSending, kAwaiting };

  void end(std::uint64_t now_us, const RequestTiming& t) {
    phase_ = Phase::kIdle;
    const std::uint64_t next = request_start_us_ + t.period_us;
    next_request_us_ = next > now_us ? next : now_us;
  }

  Phase phase_ = Phase::kIdle;
  std::uint8_t attempts_ = 0;
  std::uint64_t next_request_us_ = 0, request_start_us_ = 0, deadline_us_ = 0;
  RequestCounters counters_{};
};

}  // namespace dss::drivers
