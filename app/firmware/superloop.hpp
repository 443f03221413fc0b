#pragma once
// The DSS superloop, written against the HAL concepts only: the same code runs on the emulated
// Cortex-M7 (CMSDK UARTs, timer clock, semihosting storage) and on a Linux host (ttys, ptys or
// sockets, the POSIX clock, a file). One step():
//   poll the inclinometer -> time-tag, keep in the pairing history, feed the motion detector;
//   poll the tracker -> time-tag, pair with the nearest inclinometer sample (stale beyond the
//     configured gap), motion check (hold or flag), FixEngine -> FIX frame;
//   command link: bytes -> frames -> range-checked commands -> stored -> ACK / NAK;
//   STATUS at 1 Hz; drain the transmit queue; kick the watchdog.
// A failed DSS_ASSERT in a step (assert_trap.hpp) ends that step and puts the loop in its safe
// state for good: no sensor is polled and no fix is sent, the command link still answers, STATUS
// (flag "faulted") and FAULT say where it failed, and the watchdog is no longer fed, so it resets
// the board (docs/faults.md). The host build has no watchdog and stays in the safe state.
// With an NMEA port attached and NMEA enabled, every n-th FIX also becomes NMEA sentences
// (docs/nmea.md) on that port, through a queue of its own: a full queue drops whole sentences.
// Nothing blocks: every read and write takes what is there, each bounded per step.
#include <cstdint>
#include <span>

#include "core/dss_assert.hpp"
#include "firmware/assert_trap.hpp"
#include "firmware/fix_engine.hpp"
#include "firmware/health.hpp"
#include "firmware/inclinometer_history.hpp"
#include "firmware/motion_detector.hpp"
#include "firmware/tx_queue.hpp"
#include "hal/block_storage.hpp"
#include "hal/clock.hpp"
#include "hal/serial_port.hpp"
#include "protocol/calibration_cov_link.hpp"
#include "protocol/commands.hpp"
#include "protocol/frame.hpp"
#include "protocol/messages.hpp"
#include "protocol/nmea.hpp"
#include "settings/settings_store.hpp"
#include "st16rt/st16rt_driver.hpp"
#include "tufftilt/d801_driver.hpp"

namespace dss::firmware {

struct SuperloopConfig {
  st16rt::St16Config tracker{};
  tufftilt::D801Config inclinometer{};
  std::uint64_t status_period_us = 1'000'000;  // STATUS at 1 Hz (PROTOCOL.md)
  // No result for this long: stale. Three tracker polls at 2 Hz; five inclinometer readings at 5 Hz.
  std::uint64_t tracker_silent_us = 1'500'000;
  std::uint64_t incl_silent_us = 1'000'000;
  // Beyond this gap to the nearest inclinometer sample the fix is not computed (invalid, stale):
  // the inclinometer history (6.4 s) would pair a frame with a reading of another attitude.
  std::uint64_t max_usable_gap_us = 2'000'000;
  // Bytes moved per step: a step takes ~0.2-1 ms, and 115200 baud is 11.5 bytes per ms, so 128 in
  // and 256 out keep ahead of the fix link without letting one step run long; NMEA at 9600 baud
  // needs ~1 byte per ms.
  std::size_t link_rx_bytes_per_step = 128;
  std::size_t link_tx_bytes_per_step = 256;
  std::size_t nmea_tx_bytes_per_step = 64;
  std::uint32_t (*stack_free_bytes)() = nullptr;  // start-up's painted-stack probe (MCU)
  void (*watchdog_kick)() = nullptr;
  void (*fault_hook)() = nullptr;  // test image only: runs inside the step's assert trap
};

struct SuperloopCounters {
  std::uint32_t loop_count = 0;
  std::uint32_t loop_max_us = 0;  // since the last STATUS
  std::uint32_t fixes_sent = 0, fixes_invalid = 0, fixes_held = 0, fixes_stale = 0;
  std::uint32_t commands_ok = 0, commands_nak = 0, link_ignored = 0;
  std::uint32_t link_tx_dropped = 0;
  std::uint32_t status_sent = 0;
  std::uint32_t nmea_sentences = 0;          // queued on the NMEA port
  std::uint32_t nmea_sentences_dropped = 0;  // not sent because the NMEA queue was full
};

template <hal::SerialPort TrackerPort, hal::SerialPort InclPort, hal::SerialPort LinkPort,
          hal::MonotonicClock Clock, hal::BlockStorage Storage, hal::SerialPort NmeaPort = LinkPort>
class Superloop {
 public:
  Superloop(TrackerPort& tracker, InclPort& incl, LinkPort& link, const Clock& clock,
            Storage& storage, const SuperloopConfig& config = {})
      : cfg_(config),
        clock_(clock),
        link_(link),
        tracker_(tracker, config.tracker),
        incl_(incl, config.inclinometer),
        store_(storage) {}

  // The UART for NMEA output (none: no NMEA, whatever the setting says).
  void attach_nmea(NmeaPort& port) { nmea_port_ = &port; }

  // Loads the stored settings (or the defaults) and configures everything from them.
  void start() {
    AssertTrap::install();
    const settings::LoadReport rep = store_.load(settings_);
    from_storage_ = rep.source != settings::LoadSource::kDefaults;
    slot_recovered_ = rep.corrupt_slots > 0 && from_storage_;
    if (rep.corrupt_slots > 0 && !from_storage_) {
      storage_fault_ = true;
      note_error(protocol::ErrorSource::kStorage, static_cast<std::uint8_t>(rep.last_error));
    }
    apply_settings();
    next_status_us_ = clock_.now_us();
  }

  void step() {
    const std::uint64_t now = clock_.now_us();
    if (!faulted_ && !AssertTrap::run([this, now] { work(now); })) enter_safe_state(now);
    if (faulted_) safe_work(now);
    tx_.drain(link_, cfg_.link_tx_bytes_per_step);
    if (nmea_port_) nmea_tx_.drain(*nmea_port_, cfg_.nmea_tx_bytes_per_step);
    if (cfg_.watchdog_kick && !faulted_) cfg_.watchdog_kick();
    const std::uint64_t took = clock_.now_us() - now;
    if (took > counters_.loop_max_us) counters_.loop_max_us = static_cast<std::uint32_t>(took);
    ++counters_.loop_count;
  }

  const protocol::Settings& settings() const { return settings_; }
  const SuperloopCounters& counters() const { return counters_; }
  const FixEngine& engine() const { return engine_; }
  bool tx_idle() const { return tx_.size() == 0; }
  bool faulted() const { return faulted_; }

 private:
  static constexpr std::uint64_t kInclLatencyUs = 50'000;  // a reply line at 9600 baud
  // A tracker stamp is taken (mapped through SET_TIME) when it lies within this window of the
  // arrival on our clock: up to 2 s old (a slow multi-frame reply, a retry) and at most 0.2 s in
  // the future (the SET_TIME round trip and clock rate error); outside it our UTC is wrong or the
  // stamp is, and the arrival time is the better tag.
  static constexpr std::int64_t kStampMaxAgeUs = 2'000'000;
  static constexpr std::int64_t kStampMaxLeadUs = 200'000;

  void work(std::uint64_t now) {
    if (cfg_.fault_hook) cfg_.fault_hook();
    poll_inclinometer(now);
    poll_tracker(now);
    poll_link(now);
    status_if_due(now);
  }

  // The safe state: commands still answered, STATUS and FAULT at 1 Hz, nothing else.
  void safe_work(std::uint64_t now) {
    poll_link(now);
    status_if_due(now);
  }

  void enter_safe_state(std::uint64_t now) {
    faulted_ = true;
    fault_uptime_ms_ = static_cast<std::uint32_t>(now / 1000u);
    engine_.reset_pool();
    note_error(protocol::ErrorSource::kAssert, 0);
    send_fault();
  }

  void status_if_due(std::uint64_t now) {
    if (now < next_status_us_) return;
    send_status(now);
    if (faulted_) send_fault();
    next_status_us_ += cfg_.status_period_us;
    if (next_status_us_ <= now) next_status_us_ = now + cfg_.status_period_us;
  }

  void send_fault() {
    const AssertRecord& a = AssertTrap::record();
    protocol::FaultMessage m{a.count, a.file_id, a.line, a.value, fault_uptime_ms_};
    std::uint8_t p[protocol::kFaultPayloadSize];
    send_frame(protocol::kMsgFault, p, protocol::encode_fault(m, p, sizeof p));
  }

  void apply_settings() {
    engine_.configure(settings_);
    MotionLimits ml;
    ml.incl_sigma_rad = settings_.limits.motion_incl_sigma_arcsec * kRadPerArcsec;
    ml.rate_rad_per_s = settings_.limits.motion_rate_deg_s * kRadPerDeg;
    ml.settle_us = static_cast<std::uint64_t>(settings_.limits.settle_ms) * 1000u;
    motion_.set_limits(ml);
    nmea_fix_count_ = 0;  // a new rate counts from the next fix
    settings_crc_ = protocol::settings_crc(settings_);
  }

  void note_error(protocol::ErrorSource src, std::uint8_t code) {
    last_error_source_ = static_cast<std::uint8_t>(src);
    last_error_code_ = code;
    last_error_ms_ = static_cast<std::uint32_t>(clock_.now_us() / 1000u);
  }

  void poll_inclinometer(std::uint64_t now) {
    const tufftilt::D801DriverEvent e = incl_.poll(now);
    if (e == tufftilt::D801DriverEvent::kReading) {
      const tufftilt::D801Reading& r = incl_.reading();
      InclinometerSample s;
      s.t_mono_us = now > kInclLatencyUs ? now - kInclLatencyUs : 0;
      s.x_rad = r.x_deg * kRadPerDeg;
      s.y_rad = r.y_deg * kRadPerDeg;
      s.temp_c = r.temp_c;
      history_.push(s);
      motion_.add_inclinometer(s.t_mono_us, s.x_rad, s.y_rad);
      incl_seen_ = true;
      incl_last_us_ = now;
      incl_bytes_at_last_ = incl_.counters().line.bytes;
    } else if (e == tufftilt::D801DriverEvent::kLost) {
      note_error(protocol::ErrorSource::kInclinometer, incl_.disconnected() ? 2 : 1);
    }
  }

  void poll_tracker(std::uint64_t now) {
    const st16rt::St16Event e = tracker_.poll(now);
    if (e == st16rt::St16Event::kLost) {
      note_error(protocol::ErrorSource::kTracker, tracker_.disconnected() ? 2 : 1);
      motion_.reset_attitude();
      return;
    }
    if (e != st16rt::St16Event::kResult) return;
    tracker_seen_ = true;
    tracker_last_us_ = now;
    tracker_bytes_at_last_ = tracker_.counters().link.bytes;
    process_tracker(tracker_.result(), now);
  }

  void process_tracker(const st16rt::TrackerResult& r, std::uint64_t now) {
    using namespace protocol;
    // Time-tag: the stamped exposure on our clock when our UTC is set and agrees, else arrival.
    std::uint64_t t_mono = now;
    if (time_set_) {
      const std::int64_t cand = r.t_exposure_us - utc_offset_us_;
      if (cand >= static_cast<std::int64_t>(now) - kStampMaxAgeUs &&
          cand <= static_cast<std::int64_t>(now) + kStampMaxLeadUs)
        t_mono = cand < 0 ? 0 : static_cast<std::uint64_t>(cand);
    }
    if (r.attitude_valid) {
      const Quat q(r.q_si[0], r.q_si[1], r.q_si[2], r.q_si[3]);
      motion_.add_attitude(t_mono, r.t_exposure_us, q);
    }
    const bool moving = motion_.moving_or_settling(now);
    if (moving && settings_.batch.motion_policy == static_cast<std::uint8_t>(MotionPolicy::kHold)) {
      ++counters_.fixes_held;
      engine_.reset_pool();
      return;
    }
    InclinometerSample sample;
    std::uint64_t gap = 0;
    const bool have = history_.nearest(t_mono, sample, gap);
    FrameConditions cond;
    cond.moving = moving;
    cond.stale = !have || gap > settings_.limits.max_pair_gap_us;
    FixMessage fix;
    if (!have || gap > cfg_.max_usable_gap_us) {
      engine_.reset_pool();
      fix.t_utc_us = r.t_exposure_us;
      fix.n_frames = 1;
      fix.flags = static_cast<std::uint16_t>(kFixStale | (moving ? kFixMoving : 0) |
                                             (settings_.calibration_set ? 0 : kFixDefaultCalibration));
      send_fix(fix);
      return;
    }
    if (engine_.add_frame(r, sample, cond, fix)) {
      if (!(fix.flags & kFixValid)) note_error(ErrorSource::kSolver, static_cast<std::uint8_t>(engine_.counters().last_solve_status));
      const std::uint16_t fix_sequence = tx_seq_;
      if (send_fix(fix)) send_integrity(fix_sequence);
    }
  }

  // The INTEGRITY message naming the FIX just sent by its sequence number.
  void send_integrity(std::uint16_t fix_sequence) {
    protocol::IntegrityMessage m = engine_.last_integrity();
    m.fix_sequence = fix_sequence;
    std::uint8_t p[protocol::kIntegrityPayloadSize];
    const std::size_t n = protocol::encode_integrity(m, p, sizeof p);
    send_frame(protocol::kMsgIntegrity, p, n);
  }

  bool send_fix(const protocol::FixMessage& fix) {
    send_nmea(fix);
    std::uint8_t p[protocol::kFixPayloadSize];
    const std::size_t n = protocol::encode_fix(fix, p, sizeof p);
    if (!send_frame(protocol::kMsgFix, p, n)) return false;
    ++counters_.fixes_sent;
    if (!(fix.flags & protocol::kFixValid)) ++counters_.fixes_invalid;
    if (fix.flags & protocol::kFixStale) ++counters_.fixes_stale;
    return true;
  }

  void send_nmea(const protocol::FixMessage& fix) {
    const protocol::NmeaSettings& n = settings_.nmea;
    if (!nmea_port_ || !n.enabled) return;
    if (nmea_fix_count_++ % n.every_nth != 0) return;
    protocol::nmea::for_each_sentence(fix, n, [this](const char* text, std::size_t len) {
      if (nmea_tx_.push(reinterpret_cast<const std::uint8_t*>(text), len)) ++counters_.nmea_sentences;
      else ++counters_.nmea_sentences_dropped;
    });
  }

  bool send_frame(std::uint8_t id, const std::uint8_t* payload, std::size_t n) {
    DSS_ASSERT(n > 0 && n <= protocol::kMaxPayload, n);  // every encoder fits its buffer
    std::uint8_t wire[protocol::kMaxWireSize];
    const std::size_t k = protocol::encode_frame(id, tx_seq_, payload, n, wire, sizeof wire);
    if (k == 0 || !tx_.push(wire, k)) {
      ++counters_.link_tx_dropped;
      return false;
    }
    ++tx_seq_;
    return true;
  }

  void send_nak(std::uint8_t id, std::uint16_t seq, protocol::NakReason reason, std::uint8_t field) {
    protocol::NakMessage m{id, seq, static_cast<std::uint8_t>(reason), field};
    std::uint8_t p[8];
    const std::size_t n = protocol::encode_nak(m, p, sizeof p);
    send_frame(protocol::kMsgNak, p, n);
    ++counters_.commands_nak;
    note_error(protocol::ErrorSource::kCommandLink, static_cast<std::uint8_t>(reason));
  }

  void send_ack(std::uint8_t id, std::uint16_t seq) {
    protocol::AckMessage m{id, seq, settings_crc_};
    std::uint8_t p[8];
    const std::size_t n = protocol::encode_ack(m, p, sizeof p);
    send_frame(protocol::kMsgAck, p, n);
    ++counters_.commands_ok;
  }

  void poll_link(std::uint64_t now) {
    std::uint8_t buf[64];
    std::size_t total = 0;
    while (total < cfg_.link_rx_bytes_per_step) {
      const hal::IoResult r = link_.read(std::span<std::uint8_t>(buf, sizeof buf));
      if (!r.ok() || r.count == 0) break;
      total += r.count;
      for (std::size_t i = 0; i < r.count; ++i) {
        const protocol::RxEvent e = rx_.push(buf[i]);
        if (e == protocol::RxEvent::kFrame) {
          on_command(rx_.frame(), now);
        } else if (e == protocol::RxEvent::kError) {
          on_bad_frame();
        }
      }
    }
  }

  void on_bad_frame() {
    using protocol::FrameError;
    using protocol::NakReason;
    const FrameError e = rx_.error();
    const NakReason reason = e == FrameError::kBadCrc       ? NakReason::kBadCrc
                             : e == FrameError::kBadVersion ? NakReason::kBadVersion
                                                            : NakReason::kBadFraming;
    const bool hdr = rx_.raw_header_available();
    cov_staging_.has_first = false;  // a refused frame, like a refused command, ends an upload
    send_nak(hdr ? rx_.raw_message_id() : 0xFF, hdr ? rx_.raw_sequence() : 0xFFFF, reason, 0xFF);
  }

  void on_command(const protocol::Frame& f, std::uint64_t now) {
    using namespace protocol;
    if (!is_command_id(f.message_id)) {
      ++counters_.link_ignored;  // not for us (e.g. our own frames looped back): skipped
      return;
    }
    Settings next = settings_;
    const CommandOutcome o = apply_command(f, settings_, cov_staging_, next);
    if (o.reason != NakReason::kNone) {
      send_nak(f.message_id, f.sequence, o.reason, o.field);
      return;
    }
    if (o.time_set) {
      utc_offset_us_ = o.t_utc_us - static_cast<std::int64_t>(now);
      time_set_ = true;
    }
    if (o.send_settings) send_settings();
    if (o.settings_changed) {
      const hal::StorageStatus st = store_.save(next);
      if (st != hal::StorageStatus::kOk) {
        storage_fault_ = true;
        note_error(ErrorSource::kStorage, static_cast<std::uint8_t>(st));
        send_nak(f.message_id, f.sequence, NakReason::kStorageFailed, 0xFF);
        return;
      }
      storage_fault_ = false;
      from_storage_ = true;
      settings_ = next;
      apply_settings();
    }
    send_ack(f.message_id, f.sequence);
  }

  // GET_SETTINGS: the record, then the covariance's two parts (PROTOCOL.md, 0x05 and 0x08), all
  // three or none: a reply without its parts would read as "no covariance". None when the
  // transmit queue lacks room for all of them (counted as dropped; the host asks again).
  void send_settings() {
    using namespace protocol;
    constexpr std::size_t kReplyWire = wire_size(encoded_size<Settings>()) + 2 * wire_size(kCovPartPayloadMax);
    if (tx_.free() < kReplyWire) {
      counters_.link_tx_dropped += static_cast<std::uint32_t>(1 + kCovParts);
      return;
    }
    std::uint8_t p[kMaxPayload];
    send_frame(kMsgSettings, p, write_settings(settings_, p, sizeof p));
    for (int part = 0; part < kCovParts; ++part)
      send_frame(kMsgCalibrationCov, p, encode_calibration_cov_part(settings_.calibration_cov, part, p, sizeof p));
  }

  protocol::SensorState sensor_state(bool seen, std::uint64_t last_us, std::uint64_t silent_us,
                                     std::uint32_t bytes_now, std::uint32_t bytes_at_last,
                                     std::uint64_t now) const {
    if (!seen) return bytes_now > 0 ? protocol::SensorState::kError : protocol::SensorState::kNoData;
    if (now - last_us <= silent_us) return protocol::SensorState::kOk;
    return bytes_now != bytes_at_last ? protocol::SensorState::kError : protocol::SensorState::kStale;
  }

  void send_status(std::uint64_t now) {
    using namespace protocol;
    StatusMessage s;
    s.uptime_us = now;
    if (time_set_) s.t_utc_us = static_cast<std::int64_t>(now) + utc_offset_us_;
    s.settings_sequence = store_.sequence();
    s.settings_crc = settings_crc_;
    std::uint16_t flags = 0;
    if (time_set_) flags |= kStatusTimeSet;
    if (!settings_.calibration_set) flags |= kStatusDefaultCalibration;
    if (from_storage_) flags |= kStatusSettingsFromStorage;
    if (storage_fault_) flags |= kStatusStorageFault;
    if (motion_.moving(now)) flags |= kStatusMoving;
    if (motion_.settling(now)) flags |= kStatusSettling;
    if (slot_recovered_) flags |= kStatusSlotRecovered;
    if (faulted_) flags |= kStatusFaulted;
    s.flags = flags;
    const AssertRecord& a = AssertTrap::record();
    s.assert_count = a.count;
    s.assert_file_id = a.file_id;
    s.assert_line = a.line;
    s.assert_value = a.value;
    s.last_error_source = last_error_source_;
    s.last_error_code = last_error_code_;
    s.last_error_uptime_ms = last_error_ms_;
    s.loop_count = counters_.loop_count;
    s.loop_max_us = counters_.loop_max_us;
    s.fixes_sent = counters_.fixes_sent;
    s.fixes_invalid = counters_.fixes_invalid;
    s.fixes_held = counters_.fixes_held;
    s.fixes_stale = counters_.fixes_stale;
    s.outliers_rejected = engine_.counters().outliers_rejected;
    s.commands_ok = counters_.commands_ok;
    s.commands_nak = counters_.commands_nak;
    s.link_bad_frames = rx_.counters().bad_total();
    s.link_tx_dropped = counters_.link_tx_dropped;
    s.stack_free_bytes = cfg_.stack_free_bytes ? cfg_.stack_free_bytes() : 0u;
    const st16rt::St16Counters tc = tracker_.counters();
    const tufftilt::D801DriverCounters ic = incl_.counters();
    s.tracker.state = tracker_.disconnected()
                          ? SensorState::kStale
                          : sensor_state(tracker_seen_, tracker_last_us_, cfg_.tracker_silent_us,
                                         tc.link.bytes, tracker_bytes_at_last_, now);
    s.inclinometer.state = incl_.disconnected()
                               ? SensorState::kStale
                               : sensor_state(incl_seen_, incl_last_us_, cfg_.incl_silent_us,
                                              ic.line.bytes, incl_bytes_at_last_, now);
    fill_tracker_counters(tc, s.tracker);
    fill_inclinometer_counters(ic, s.inclinometer);
    std::uint8_t p[kMaxPayload];
    const std::size_t n = encode_status(s, p, sizeof p);
    if (send_frame(kMsgStatus, p, n)) ++counters_.status_sent;
    counters_.loop_max_us = 0;
  }

  SuperloopConfig cfg_;
  const Clock& clock_;
  LinkPort& link_;
  st16rt::St16Driver<TrackerPort> tracker_;
  tufftilt::D801Driver<InclPort> incl_;
  settings::SettingsStore<Storage> store_;
  protocol::Settings settings_{};
  protocol::CovUploadStaging cov_staging_{};
  std::uint32_t settings_crc_ = 0;
  FixEngine engine_;
  InclinometerHistory history_;
  MotionDetector motion_;
  protocol::FrameReceiver rx_;
  // Room for a SETTINGS reply, a STATUS, a FIX and its INTEGRITY and the ACKs of a burst of
  // commands queued in one step, while the UART drains 11.5 bytes per ms.
  static constexpr std::size_t kLinkTxQueueBytes = 2048;
  static_assert(kLinkTxQueueBytes >= 4 * protocol::kMaxWireSize,
                "a settings reply (SETTINGS and the two covariance parts) and a fix with room to spare");
  static_assert(protocol::kCovPartPayloadMax <= protocol::kMaxPayload);
  TxQueue<kLinkTxQueueBytes> tx_;
  NmeaPort* nmea_port_ = nullptr;
  static constexpr std::size_t kNmeaTxQueueBytes = 1024;  // three fixes of all four sentences
  static_assert(kNmeaTxQueueBytes >= 3 * 4 * protocol::nmea::kMaxSentenceChars, "three fixes of all four sentences");
  TxQueue<kNmeaTxQueueBytes> nmea_tx_;
  std::uint32_t nmea_fix_count_ = 0;
  std::uint16_t tx_seq_ = 0;
  SuperloopCounters counters_;
  std::uint64_t next_status_us_ = 0;
  bool time_set_ = false;
  bool faulted_ = false;  // a DSS_ASSERT failed: the safe state until the board resets
  std::uint32_t fault_uptime_ms_ = 0;
  std::int64_t utc_offset_us_ = 0;
  bool from_storage_ = false, storage_fault_ = false, slot_recovered_ = false;
  bool tracker_seen_ = false, incl_seen_ = false;
  std::uint64_t tracker_last_us_ = 0, incl_last_us_ = 0;
  std::uint32_t tracker_bytes_at_last_ = 0, incl_bytes_at_last_ = 0;
  std::uint8_t last_error_source_ = 0, last_error_code_ = 0;
  std::uint32_t last_error_ms_ = 0;
};

}  // namespace dss::firmware
