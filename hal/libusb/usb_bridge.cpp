#include "hal/libusb/usb_bridge.hpp"

#include <algorithm>

namespace dss::hal::usb {

namespace {
constexpr std::uint8_t kVendorOut = 0x40;
constexpr std::uint8_t kClassInterfaceOut = 0x21;
constexpr std::uint8_t kFtdiReset = 0x00, kFtdiModemCtrl = 0x01, kFtdiFlowCtrl = 0x02,
                       kFtdiBaud = 0x03, kFtdiData = 0x04, kFtdiLatency = 0x09;
constexpr std::uint8_t kCdcSetLineCoding = 0x20, kCdcSetControlLineState = 0x22;
constexpr std::uint8_t kLineOverrun = 0x02, kLineParity = 0x04, kLineFraming = 0x08, kLineBreak = 0x10;
}  // namespace

bool ftdi_divisor(std::uint32_t baud, std::uint16_t& value, std::uint16_t& index, std::uint32_t& actual) {
  if (baud < 183 || baud > 3'000'000) return false;
  // Divisor of the 24 MHz (3 MHz x 8) reference in eighths; try the rounded-down one and the next.
  static constexpr std::uint32_t kFracCode[8] = {0, 3, 2, 4, 1, 5, 6, 7};
  const std::uint32_t base = 24'000'000u / baud;
  std::uint32_t best = 0, best_rate = 0, best_err = UINT32_MAX;
  for (std::uint32_t d = base; d <= base + 1; ++d) {
    std::uint32_t t = d;
    if (t <= 8) t = 8;             // 3 Mbaud
    else if (t < 12) t = 12;       // 9..11 not supported (2 Mbaud is 12... encoded specially)
    else if (t > 0x1FFFF) t = 0x1FFFF;
    const std::uint32_t rate = (24'000'000u + t / 2) / t;
    const std::uint32_t err = rate > baud ? rate - baud : baud - rate;
    if (err < best_err) best = t, best_rate = rate, best_err = err;
  }
  std::uint32_t enc = (best >> 3) | (kFracCode[best & 7] << 14);
  if (enc == 1) enc = 0;                // 3 Mbaud
  else if (enc == 0x4001) enc = 1;      // 2 Mbaud
  value = static_cast<std::uint16_t>(enc & 0xFFFF);
  index = static_cast<std::uint16_t>(enc >> 16);
  actual = best_rate;
  return true;
}

std::array<std::uint8_t, 7> cdc_line_coding(const LineSettings& s) {
  return {static_cast<std::uint8_t>(s.baud), static_cast<std::uint8_t>(s.baud >> 8),
          static_cast<std::uint8_t>(s.baud >> 16), static_cast<std::uint8_t>(s.baud >> 24),
          static_cast<std::uint8_t>(s.stop_bits == StopBits::kTwo ? 2 : 0),
          static_cast<std::uint8_t>(s.parity == Parity::kOdd ? 1 : s.parity == Parity::kEven ? 2 : 0),
          s.data_bits};
}

IoStatus UsbBridge::map(UsbStatus s) {
  switch (s) {
    case UsbStatus::kOk: return IoStatus::kOk;
    case UsbStatus::kBusy: return IoStatus::kWouldBlock;
    case UsbStatus::kTimeout: return IoStatus::kTimeout;
    case UsbStatus::kStall: ++counters_.stalls; return IoStatus::kError;
    case UsbStatus::kNoDevice: ++counters_.unplugs; return IoStatus::kDisconnected;
    case UsbStatus::kError: return IoStatus::kError;
  }
  return IoStatus::kError;
}

IoStatus UsbBridge::control(std::uint8_t type, std::uint8_t req, std::uint16_t value,
                            std::uint16_t index, std::span<const std::uint8_t> data) {
  return map(t_.control_out({type, req, value, index}, data));
}

IoStatus UsbBridge::configure(const LineSettings& s) {
  if (s.baud == 0 || s.data_bits < 5 || s.data_bits > 8) return IoStatus::kInvalidArgument;
  const std::uint16_t ifc = cfg_.control_interface;
  if (cfg_.kind == BridgeKind::kCdcAcm) {
    if (s.flow != FlowControl::kNone) return IoStatus::kUnsupported;  // CDC has no flow request
    const auto coding = cdc_line_coding(s);
    IoStatus st = control(kClassInterfaceOut, kCdcSetLineCoding, 0, ifc, coding);
    if (st != IoStatus::kOk) return st;
    st = control(kClassInterfaceOut, kCdcSetControlLineState, 0x0003, ifc);  // DTR | RTS
    if (st == IoStatus::kOk) actual_baud_ = s.baud;
    return st;
  }
  if (s.data_bits < 7) return IoStatus::kUnsupported;  // FT232 does 7 or 8
  std::uint16_t value = 0, index = 0;
  std::uint32_t actual = 0;
  if (!ftdi_divisor(s.baud, value, index, actual)) return IoStatus::kUnsupported;
  const std::uint16_t data = static_cast<std::uint16_t>(
      s.data_bits | (s.parity == Parity::kOdd ? 1 : s.parity == Parity::kEven ? 2 : 0) << 8 |
      (s.stop_bits == StopBits::kTwo ? 2 : 0) << 11);
  const struct {
    std::uint8_t req;
    std::uint16_t value, index;
  } seq[] = {
      {kFtdiReset, 0, ifc},
      {kFtdiBaud, value, static_cast<std::uint16_t>(index | ifc)},
      {kFtdiData, data, ifc},
      {kFtdiFlowCtrl, 0, static_cast<std::uint16_t>((s.flow == FlowControl::kRtsCts ? 0x0100 : 0) | ifc)},
      {kFtdiModemCtrl, 0x0303, ifc},  // DTR and RTS on
      {kFtdiLatency, cfg_.latency_ms, ifc},
  };
  for (const auto& r : seq) {
    const IoStatus st = control(kVendorOut, r.req, r.value, r.index);
    if (st != IoStatus::kOk) return st;
  }
  actual_baud_ = actual;
  return IoStatus::kOk;
}

void UsbBridge::fill() {
  std::array<std::uint8_t, 4096> raw{};
  const UsbXfer x = t_.bulk_in(raw);
  if (x.status != UsbStatus::kOk) {
    in_len_ = in_off_ = 0;
    if (x.status == UsbStatus::kNoDevice) ++counters_.unplugs;
    return;
  }
  in_len_ = in_off_ = 0;
  if (cfg_.kind == BridgeKind::kCdcAcm) {
    std::copy(raw.begin(), raw.begin() + static_cast<std::ptrdiff_t>(x.count), in_.begin());
    in_len_ = x.count;
    return;
  }
  const std::size_t mp = cfg_.max_packet < 3 ? 64 : cfg_.max_packet;
  for (std::size_t at = 0; at < x.count; at += mp) {
    const std::size_t n = std::min(mp, x.count - at);
    if (n < 2) break;
    const std::uint8_t line = raw[at + 1];
    if (line & kLineOverrun) ++counters_.overruns;
    if (line & kLineParity) ++counters_.parity_errors;
    if (line & kLineFraming) ++counters_.framing_errors;
    if (line & kLineBreak) ++counters_.breaks;
    std::copy(raw.begin() + static_cast<std::ptrdiff_t>(at + 2),
              raw.begin() + static_cast<std::ptrdiff_t>(at + n), in_.begin() + static_cast<std::ptrdiff_t>(in_len_));
    in_len_ += n - 2;
  }
}

IoResult UsbBridge::read(std::span<std::uint8_t> rx) {
  if (in_off_ >= in_len_) {
    const std::uint32_t unplugs = counters_.unplugs;
    fill();
    if (counters_.unplugs != unplugs) return {IoStatus::kDisconnected, 0};
  }
  const std::size_t n = std::min(rx.size(), in_len_ - in_off_);
  if (n == 0) return {IoStatus::kNoData, 0};
  std::copy(in_.begin() + static_cast<std::ptrdiff_t>(in_off_),
            in_.begin() + static_cast<std::ptrdiff_t>(in_off_ + n), rx.begin());
  in_off_ += n;
  return {IoStatus::kOk, n};
}

IoResult UsbBridge::write(std::span<const std::uint8_t> tx) {
  if (tx.empty()) return {IoStatus::kOk, 0};
  const UsbXfer x = t_.bulk_out(tx);
  const IoStatus st = map(x.status);
  if (st != IoStatus::kOk) return {st, 0};
  if (x.count == 0) return {IoStatus::kWouldBlock, 0};
  return {IoStatus::kOk, x.count};
}

void UsbBridge::discard_input() {
  in_len_ = in_off_ = 0;
  if (cfg_.kind == BridgeKind::kFtdi) control(kVendorOut, kFtdiReset, 1, cfg_.control_interface);  // purge RX
}

}  // namespace dss::hal::usb
