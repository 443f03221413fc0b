// HAL: block records and their corruption statuses (fake and file backends), the fake serial
// port's scripting and recording, termios2 on a pty (non-standard baud), TCP, and the CMSDK UART
// backend's logic against a register block in RAM.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <string>

#include "hal/block_storage.hpp"
#include "hal/fake/fake_block_storage.hpp"
#include "hal/fake/fake_serial_port.hpp"
#include "hal/posix/file_block_storage.hpp"
#include "hal/posix/pty_pair.hpp"
#include "hal/posix/tcp_port.hpp"
#include "hal/posix/tty_port.hpp"
#include "mcu/cmsdk_uart.hpp"
#include "mcu/cmsdk_watchdog.hpp"

namespace dss::hal {
namespace {

using Bytes = std::vector<std::uint8_t>;

TEST(Crc32c, CheckValue) {
  constexpr std::uint8_t k[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  static_assert(crc32c(k) == 0xE3069283u);
  EXPECT_EQ(crc32c(k), 0xE3069283u);
}

template <typename S>
void exercise_storage(S& s) {
  Bytes out(s.payload_capacity(), 0);
  std::size_t n = 99;
  EXPECT_EQ(s.read(0, out, n), StorageStatus::kBlank);
  EXPECT_EQ(n, 99u);
  const Bytes payload{1, 2, 3, 4, 5};
  ASSERT_EQ(s.write(0, payload), StorageStatus::kOk);
  ASSERT_EQ(s.read(0, out, n), StorageStatus::kOk);
  EXPECT_EQ(Bytes(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n)), payload);
  Bytes small(2);
  EXPECT_EQ(s.read(0, small, n), StorageStatus::kTooLarge);
  EXPECT_EQ(s.read(s.block_count(), out, n), StorageStatus::kOutOfRange);
  EXPECT_EQ(s.write(1, Bytes(s.payload_capacity() + 1, 7)), StorageStatus::kTooLarge);
  EXPECT_EQ(s.write(1, Bytes(s.payload_capacity(), 7)), StorageStatus::kOk);
  EXPECT_EQ(s.erase(0), StorageStatus::kOk);
  EXPECT_EQ(s.read(0, out, n), StorageStatus::kBlank);
}

TEST(BlockStorage, FakeBackendRecordsAndReportsCorruption) {
  fake::FakeBlockStorage s(4, 64);
  exercise_storage(s);
  const Bytes payload{9, 8, 7};
  ASSERT_EQ(s.write(2, payload), StorageStatus::kOk);
  Bytes out(64);
  std::size_t n = 0;
  for (std::size_t byte : {0u, 4u, 6u, 9u, 11u, 13u}) {  // magic, length, ~length, payload, CRC, tail
    ASSERT_EQ(s.write(2, payload), StorageStatus::kOk);
    s.flip_bit(2, byte, 3);
    n = 123;
    EXPECT_EQ(s.read(2, out, n), StorageStatus::kCorrupt) << byte;
    EXPECT_EQ(n, 123u);
  }
  s.tear_next_write(7);
  EXPECT_EQ(s.write(3, payload), StorageStatus::kIoError);
  EXPECT_EQ(s.read(3, out, n), StorageStatus::kCorrupt);
  s.set_failing(true);
  EXPECT_EQ(s.read(1, out, n), StorageStatus::kIoError);
  EXPECT_GT(s.reads, 5);
}

TEST(BlockStorage, FileBackendPersistsAcrossReopen) {
  char path[] = "/tmp/dss_blocks_XXXXXX";
  const int fd = ::mkstemp(path);
  ASSERT_GE(fd, 0);
  ::close(fd);
  {
    posix::FileBlockStorage s;
    ASSERT_EQ(s.open(path, 4, 128), StorageStatus::kOk);
    exercise_storage(s);
    ASSERT_EQ(s.write(3, Bytes{42, 43}), StorageStatus::kOk);
  }
  posix::FileBlockStorage s;
  ASSERT_EQ(s.open(path, 4, 128), StorageStatus::kOk);
  Bytes out(128);
  std::size_t n = 0;
  ASSERT_EQ(s.read(3, out, n), StorageStatus::kOk);
  EXPECT_EQ(n, 2u);
  EXPECT_EQ(out[1], 43);
  ::unlink(path);
}

TEST(FakeSerialPort, ScriptsBytesFaultsAndRecordsCalls) {
  fake::FakeSerialPort p;
  std::uint8_t buf[4];
  EXPECT_EQ(p.read(buf).status, IoStatus::kNoData);
  p.push_rx("abcdef");
  p.max_read_chunk = 3;
  EXPECT_EQ(p.read(buf).count, 3u);
  p.fail_reads(IoStatus::kError, 1);
  EXPECT_EQ(p.read(buf).status, IoStatus::kError);
  EXPECT_EQ(p.read(buf).count, 3u);
  p.tx_capacity = 0;
  const std::uint8_t out[] = {1, 2};
  EXPECT_EQ(p.write(out).status, IoStatus::kWouldBlock);
  p.tx_capacity = 1;
  EXPECT_EQ(p.write(out).count, 1u);
  std::size_t off = 0;
  EXPECT_EQ(write_pending(p, std::span<const std::uint8_t>(out), off), IoStatus::kOk);
  EXPECT_EQ(off, 2u);
  p.set_disconnected(true);
  EXPECT_EQ(p.configure(line_8n1(9600)), IoStatus::kDisconnected);
  EXPECT_EQ(p.count(fake::SerialOp::kRead), 4u);
  EXPECT_EQ(p.count(fake::SerialOp::kWrite), 4u);
  EXPECT_EQ(p.tx(), (Bytes{1, 1, 2}));
}

TEST(TtyPort, AcceptsNonStandardBaudOnAPtyAndMovesBytesBothWays) {
  posix::PtyMaster m;
  ASSERT_EQ(m.open(), IoStatus::kOk);
  posix::TtyPort t;
  ASSERT_EQ(t.open(m.slave_path(), line_8n1(250000)), IoStatus::kOk);
  EXPECT_EQ(t.actual_baud(), 250000u);
  ASSERT_EQ(t.configure(line_8n1(115200)), IoStatus::kOk);
  EXPECT_EQ(t.actual_baud(), 115200u);
  const std::uint8_t msg[] = {0x00, 0x0D, 0x0A, 0xC0, 0xFF, 0x11, 0x13};  // raw: no mapping, no XON/XOFF
  ASSERT_EQ(t.write(msg).count, sizeof msg);
  std::uint8_t buf[16];
  std::size_t got = 0;
  for (int i = 0; i < 100 && got < sizeof msg; ++i) {
    const IoResult r = m.read(std::span<std::uint8_t>(buf + got, sizeof buf - got));
    if (r.ok()) got += r.count;
    else ::usleep(1000);
  }
  ASSERT_EQ(got, sizeof msg);
  EXPECT_EQ(Bytes(buf, buf + got), Bytes(msg, msg + sizeof msg));
  ASSERT_EQ(m.write(msg).count, sizeof msg);
  got = 0;
  for (int i = 0; i < 100 && got < sizeof msg; ++i) {
    const IoResult r = t.read(std::span<std::uint8_t>(buf + got, sizeof buf - got));
    if (r.ok()) got += r.count;
    else ::usleep(1000);
  }
  EXPECT_EQ(Bytes(buf, buf + got), Bytes(msg, msg + sizeof msg));
  EXPECT_EQ(t.configure(LineSettings{0}), IoStatus::kInvalidArgument);
}

TEST(TtyPort, MissingDeviceAndNonTtyAreReported) {
  posix::TtyPort t;
  EXPECT_EQ(t.open("/dev/does-not-exist-dss", line_8n1(9600)), IoStatus::kDisconnected);
  EXPECT_EQ(t.open("/dev/null", line_8n1(9600)), IoStatus::kUnsupported);
}

TEST(TcpPort, ClientServerRoundTripAndRefusedPort) {
  posix::TcpServerPort server;
  ASSERT_EQ(server.listen(0), IoStatus::kOk);
  posix::TcpClientPort client;
  ASSERT_EQ(client.open("127.0.0.1", server.port()), IoStatus::kOk);
  const std::uint8_t msg[] = {1, 2, 3};
  std::size_t off = 0;
  for (int i = 0; i < 100 && write_pending(client, std::span<const std::uint8_t>(msg), off) != IoStatus::kOk; ++i)
    ::usleep(1000);
  std::uint8_t buf[8];
  IoResult r{};
  for (int i = 0; i < 100; ++i) {
    r = server.read(buf);
    if (r.ok()) break;
    ::usleep(1000);
  }
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.count, 3u);
  server.drop_client();
  IoStatus st = IoStatus::kNoData;
  for (int i = 0; i < 100 && st != IoStatus::kDisconnected; ++i) {
    st = client.read(buf).status;
    ::usleep(1000);
  }
  EXPECT_EQ(st, IoStatus::kDisconnected);
  std::uint16_t free_port = 0;
  {
    posix::TcpServerPort probe;
    ASSERT_EQ(probe.listen(0), IoStatus::kOk);
    free_port = probe.port();
  }
  posix::TcpClientPort refused;
  EXPECT_EQ(refused.open("127.0.0.1", free_port), IoStatus::kDisconnected);
}

// The MCU backend's logic against a register block in RAM (bit 1 of STATE: RX full).
TEST(CmsdkUart, SerialPortContractOnARegisterBlock) {
  alignas(4) static std::uint32_t regs[8] = {};
  mcu::CmsdkUart u(reinterpret_cast<std::uintptr_t>(regs), 25'000'000);
  EXPECT_EQ(u.configure(line_8n1(115200)), IoStatus::kOk);
  EXPECT_EQ(regs[4], 25'000'000u / 115200u);  // BAUDDIV
  EXPECT_EQ(regs[2], 3u);                     // TX and RX enabled
  EXPECT_EQ(u.configure(line_8n1(2'000'000)), IoStatus::kUnsupported);  // BAUDDIV < 16
  LineSettings seven_e1 = line_8n1(9600);
  seven_e1.data_bits = 7;
  seven_e1.parity = Parity::kEven;
  EXPECT_EQ(u.configure(seven_e1), IoStatus::kUnsupported);
  std::uint8_t b[4];
  regs[1] = 0;
  EXPECT_EQ(u.read(b).status, IoStatus::kNoData);
  regs[1] = 1;  // TX full
  const std::uint8_t out[] = {0x41};
  EXPECT_EQ(u.write(out).status, IoStatus::kWouldBlock);
  regs[1] = 0;
  EXPECT_EQ(u.write(out).count, 1u);
  EXPECT_EQ(regs[0], 0x41u);
}

// The watchdog's register writes on a register block in RAM (LOCK at 0xC00).
TEST(CmsdkWatchdog, StartLoadsTheTimeoutEnablesResetAndLocks) {
  alignas(4) static std::uint32_t regs[0xC04 / 4] = {};
  mcu::CmsdkWatchdog w(reinterpret_cast<std::uintptr_t>(regs), 25'000'000);
  w.start(4000);
  EXPECT_EQ(regs[0], 4000u * 25'000u);  // LOAD: 4 s of WDOGCLK
  EXPECT_EQ(regs[2], 3u);               // CONTROL: INTEN | RESEN
  EXPECT_EQ(regs[3], 1u);               // INTCLR written: the counter starts from LOAD
  EXPECT_EQ(regs[0xC00 / 4], 0u);       // locked again
  regs[3] = 0;
  regs[0xC00 / 4] = 0xDEADu;
  w.kick();
  EXPECT_EQ(regs[3], 1u);
  EXPECT_EQ(regs[0xC00 / 4], 0u);
  w.start(1'000'000);  // beyond the 32-bit counter: clamped to its longest timeout
  EXPECT_EQ(regs[0], (0xFFFFFFFFu / 25'000u) * 25'000u);
  EXPECT_FALSE(w.interrupt_pending());
  regs[4] = 1;  // RIS
  EXPECT_TRUE(w.interrupt_pending());
}

}  // namespace
}  // namespace dss::hal
