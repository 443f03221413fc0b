// USB-serial bridge protocol layer through a fake transfer layer (no USB device here): the
// control requests CDC-ACM and FTDI need, FTDI status-byte stripping and error counting, stalls,
// busy OUT transfers, unplug; and the real libusb enumeration path when nothing is attached.
#include <gtest/gtest.h>

#include <deque>
#include <vector>

#include "hal/libusb/usb_bridge.hpp"
#include "hal/libusb/usb_serial_port.hpp"

namespace dss::hal::usb {
namespace {

using Bytes = std::vector<std::uint8_t>;

struct Control {
  ControlRequest req;
  Bytes data;
};

class FakeTransport final : public UsbTransport {
 public:
  std::vector<Control> controls;
  std::deque<Bytes> in;  // completed IN transfers
  Bytes out;
  UsbStatus control_status = UsbStatus::kOk;
  bool busy = false, unplugged = false;

  UsbStatus control_out(const ControlRequest& r, std::span<const std::uint8_t> d) override {
    controls.push_back({r, Bytes(d.begin(), d.end())});
    return unplugged ? UsbStatus::kNoDevice : control_status;
  }
  UsbXfer bulk_in(std::span<std::uint8_t> buf) override {
    if (unplugged) return {UsbStatus::kNoDevice, 0};
    if (in.empty()) return {UsbStatus::kOk, 0};
    Bytes b = in.front();
    in.pop_front();
    std::copy(b.begin(), b.end(), buf.begin());
    return {UsbStatus::kOk, b.size()};
  }
  UsbXfer bulk_out(std::span<const std::uint8_t> buf) override {
    if (unplugged) return {UsbStatus::kNoDevice, 0};
    if (busy) return {UsbStatus::kBusy, 0};
    const std::size_t n = std::min<std::size_t>(buf.size(), 16);
    out.insert(out.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
    return {UsbStatus::kOk, n};
  }
};

TEST(FtdiDivisor, MatchesTheLinuxFtdiSioTable) {
  // What the kernel driver (ftdi_sio, ftdi_232bm_baud_base_to_divisor) encodes for FT232BM/R.
  struct Ex { std::uint32_t baud; std::uint16_t value; };
  const Ex ex[] = {{300, 0x2710}, {600, 0x1388}, {1200, 0x09c4}, {2400, 0x04e2}, {4800, 0x0271},
                   {9600, 0x4138}, {19200, 0x809c}, {38400, 0xc04e}, {57600, 0xc034}, {115200, 0x001a},
                   {230400, 0x000d}, {460800, 0x4006}, {921600, 0x8003}, {3000000, 0x0000}};
  for (const Ex& e : ex) {
    std::uint16_t v = 0, i = 0;
    std::uint32_t actual = 0;
    ASSERT_TRUE(ftdi_divisor(e.baud, v, i, actual)) << e.baud;
    EXPECT_EQ(v, e.value) << e.baud;
    EXPECT_EQ(i, 0) << e.baud;
    EXPECT_LT(std::abs(static_cast<double>(actual) - e.baud) / e.baud, 0.03) << e.baud;
  }
  std::uint16_t v = 0, i = 0;
  std::uint32_t a = 0;
  EXPECT_FALSE(ftdi_divisor(100, v, i, a));
  EXPECT_FALSE(ftdi_divisor(4'000'000, v, i, a));
  ASSERT_TRUE(ftdi_divisor(250000, v, i, a));  // non-standard: exact on FTDI (divisor 12)
  EXPECT_EQ(a, 250000u);
}

TEST(CdcAcm, ConfigureSendsLineCodingThenDtrRts) {
  FakeTransport t;
  UsbBridge b(t, {BridgeKind::kCdcAcm, 2, 64, 2});
  LineSettings s = line_8n1(115200);
  s.parity = Parity::kEven;
  s.stop_bits = StopBits::kTwo;
  ASSERT_EQ(b.configure(s), IoStatus::kOk);
  ASSERT_EQ(t.controls.size(), 2u);
  EXPECT_EQ(t.controls[0].req.request_type, 0x21);
  EXPECT_EQ(t.controls[0].req.request, 0x20);
  EXPECT_EQ(t.controls[0].req.index, 2);
  EXPECT_EQ(t.controls[0].data, (Bytes{0x00, 0xC2, 0x01, 0x00, 2, 2, 8}));  // 115200 LE, 2 stop, even, 8
  EXPECT_EQ(t.controls[1].req.request, 0x22);
  EXPECT_EQ(t.controls[1].req.value, 0x0003);
  s.flow = FlowControl::kRtsCts;
  EXPECT_EQ(b.configure(s), IoStatus::kUnsupported);
}

TEST(Ftdi, ConfigureSendsResetBaudDataFlowModemLatency) {
  FakeTransport t;
  UsbBridge b(t, {BridgeKind::kFtdi, 0, 64, 2});
  ASSERT_EQ(b.configure(line_8n1(9600)), IoStatus::kOk);
  ASSERT_EQ(t.controls.size(), 6u);
  for (const Control& c : t.controls) EXPECT_EQ(c.req.request_type, 0x40);
  EXPECT_EQ(t.controls[0].req.request, 0x00);
  EXPECT_EQ(t.controls[1].req.request, 0x03);
  EXPECT_EQ(t.controls[1].req.value, 0x4138);
  EXPECT_EQ(t.controls[2].req.request, 0x04);
  EXPECT_EQ(t.controls[2].req.value, 0x0008);  // 8 bits, no parity, 1 stop
  EXPECT_EQ(t.controls[3].req.request, 0x02);
  EXPECT_EQ(t.controls[3].req.index, 0x0000);
  EXPECT_EQ(t.controls[4].req.request, 0x01);
  EXPECT_EQ(t.controls[5].req.request, 0x09);
  EXPECT_EQ(t.controls[5].req.value, 2);
  EXPECT_EQ(b.actual_baud(), 9600u);
  t.controls.clear();
  LineSettings s = line_8n1(19200);
  s.parity = Parity::kOdd;
  s.stop_bits = StopBits::kTwo;
  s.data_bits = 7;
  s.flow = FlowControl::kRtsCts;
  ASSERT_EQ(b.configure(s), IoStatus::kOk);
  EXPECT_EQ(t.controls[2].req.value, 7 | 1 << 8 | 2 << 11);
  EXPECT_EQ(t.controls[3].req.index, 0x0100);
  s.data_bits = 5;
  EXPECT_EQ(b.configure(s), IoStatus::kUnsupported);
}

TEST(Ftdi, StatusBytesAreStrippedPerPacketAndLineErrorsCounted) {
  FakeTransport t;
  UsbBridge b(t, {BridgeKind::kFtdi, 0, 8, 2});  // 8-byte packets: 2 status + 6 data
  t.in.push_back({0x01, 0x60});                      // status only: nothing to read
  t.in.push_back({0x01, 0x60, 'a', 'b', 'c', 'd', 'e', 'f', 0x01, 0x08, 'g', 'h'});  // framing error in 2nd
  std::uint8_t buf[32];
  EXPECT_EQ(b.read(buf).status, IoStatus::kNoData);
  const IoResult r = b.read(buf);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(Bytes(buf, buf + r.count), (Bytes{'a', 'b', 'c', 'd', 'e', 'f', 'g', 'h'}));
  EXPECT_EQ(b.counters().framing_errors, 1u);
  t.in.push_back({0x01, 0x02 | 0x04 | 0x10, 'x'});
  b.read(buf);
  EXPECT_EQ(b.counters().overruns, 1u);
  EXPECT_EQ(b.counters().parity_errors, 1u);
  EXPECT_EQ(b.counters().breaks, 1u);
}

TEST(Bridge, WriteBusyStallAndUnplugMapToSerialStatuses) {
  FakeTransport t;
  UsbBridge b(t, {BridgeKind::kCdcAcm, 0, 64, 2});
  const Bytes msg(40, 0x55);
  EXPECT_EQ(b.write(msg).count, 16u);
  t.busy = true;
  EXPECT_EQ(b.write(msg).status, IoStatus::kWouldBlock);
  t.busy = false;
  t.control_status = UsbStatus::kStall;
  EXPECT_EQ(b.configure(line_8n1(9600)), IoStatus::kError);
  EXPECT_EQ(b.counters().stalls, 1u);
  t.control_status = UsbStatus::kTimeout;
  EXPECT_EQ(b.configure(line_8n1(9600)), IoStatus::kTimeout);
  t.unplugged = true;
  std::uint8_t buf[4];
  EXPECT_EQ(b.read(buf).status, IoStatus::kDisconnected);
  EXPECT_EQ(b.write(msg).status, IoStatus::kDisconnected);
  EXPECT_EQ(b.counters().unplugs, 2u);
}

TEST(UsbSerialPort, NoDeviceAttachedIsReportedClearly) {
  UsbSerialPort p;
  const IoStatus st = p.open({0xFFFF, 0xFFFE, ""}, line_8n1(9600));
  // Here there is no such device (and maybe no USB bus at all): never kOk, always a reason.
  ASSERT_NE(st, IoStatus::kOk);
  EXPECT_FALSE(p.last_error().empty());
  if (st == IoStatus::kDisconnected) {
    EXPECT_NE(p.last_error().find("no USB device ffff:fffe attached"), std::string::npos) << p.last_error();
  } else {
    EXPECT_NE(p.last_error().find("libusb"), std::string::npos) << p.last_error();
  }
  std::uint8_t buf[4];
  EXPECT_EQ(p.read(buf).status, IoStatus::kDisconnected);
}

}  // namespace
}  // namespace dss::hal::usb
