// Fuzz target: arbitrary bytes into the firmware's command receiver (FrameReceiver + apply_command,
// with the covariance upload's staging carried from frame to frame as the firmware does) and
// every message decoder. Invariants: nothing crashes or reads out of bounds; a refused
// command leaves the settings it was given untouched; an accepted one always yields settings
// that pass the full validity check (so no input can install an out-of-range value); re-encoding
// an accepted frame's fields reproduces a frame the receiver accepts again.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "protocol/calibration_cov_link.hpp"
#include "protocol/commands.hpp"
#include "protocol/frame.hpp"
#include "protocol/messages.hpp"
#include "protocol/settings.hpp"

using namespace dss::protocol;

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

// Every setting's bytes: the record and the covariance group after it.
constexpr std::size_t kAllBytes = encoded_size<Settings>() + encoded_size<CalibrationCovSettings>();
std::size_t all_bytes(const Settings& s, std::uint8_t* out) {
  const std::size_t n = write_settings(s, out, kAllBytes);
  return n + write_calibration_cov(s.calibration_cov, out + n, kAllBytes - n);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FrameReceiver rx;
  Settings current;
  CovUploadStaging staging;
  CovReadback readback;
  std::uint8_t before[kAllBytes], after[kAllBytes];
  for (std::size_t i = 0; i < size; ++i) {
    if (rx.push(data[i]) != RxEvent::kFrame) continue;
    const Frame& f = rx.frame();
    check(f.payload_size <= kMaxPayload);

    // The firmware's path.
    const std::size_t nb = all_bytes(current, before);
    Settings next = current;
    const CommandOutcome o = apply_command(f, current, staging, next);
    const std::size_t na = all_bytes(next, after);
    if (o.reason != NakReason::kNone) {
      check(na == nb && std::memcmp(before, after, nb) == 0);
    } else if (o.settings_changed) {
      check(settings_valid(next));
      current = next;
    }
    if (o.time_set) check(o.t_utc_us >= kMinTimeUtcUs && o.t_utc_us < kMaxTimeUtcUs);

    // The host's decoders on the same payload.
    FixMessage fix;
    StatusMessage st;
    AckMessage ack;
    NakMessage nak;
    Settings s;
    if (decode_fix(f.payload, f.payload_size, fix)) check(f.payload_size == kFixPayloadSize);
    if (decode_status(f.payload, f.payload_size, st)) {
      std::uint8_t again[kMaxPayload];
      check(encode_status(st, again, sizeof again) == f.payload_size);
      check(std::memcmp(again, f.payload, f.payload_size) == 0);
    }
    (void)decode_ack(f.payload, f.payload_size, ack);
    (void)decode_nak(f.payload, f.payload_size, nak);
    if (read_settings(f.payload, f.payload_size, s)) check(settings_valid(s));
    if (readback.add(f.payload, f.payload_size)) {
      CalibrationCovSettings cov;
      if (readback.result(cov)) {
        s = Settings{};
        s.calibration_cov = cov;
        check(settings_valid(s));
      }
    }

    // Re-framing the payload gives a frame that decodes to the same bytes.
    std::uint8_t wire[kMaxWireSize];
    const std::size_t nw =
        encode_frame(f.message_id, f.sequence, f.payload, f.payload_size, wire, sizeof wire);
    check(nw > 0);
    FrameReceiver rx2;
    int frames = 0;
    for (std::size_t k = 0; k < nw; ++k) {
      if (rx2.push(wire[k]) == RxEvent::kFrame) {
        ++frames;
        check(rx2.frame().payload_size == f.payload_size);
        check(std::memcmp(rx2.frame().payload, f.payload, f.payload_size) == 0);
      }
    }
    check(frames == 1);
  }
  return 0;
}
