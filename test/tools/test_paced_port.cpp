// PacedPort (app/tools/paced_port.hpp): what `dss hil --qemu-record` sends into QEMU goes one byte
// at a time, gap_us apart, in order; writes are never refused.
#include <gtest/gtest.h>

#include <vector>

#include "tools/paced_port.hpp"

namespace {

class RecordingPort final : public dss::hal::ISerialPort {
 public:
  dss::hal::IoResult read(std::span<std::uint8_t>) override { return {}; }
  dss::hal::IoResult write(std::span<const std::uint8_t> tx) override {
    if (refuse) return {dss::hal::IoStatus::kOk, 0};
    bytes.insert(bytes.end(), tx.begin(), tx.end());
    return {dss::hal::IoStatus::kOk, tx.size()};
  }
  dss::hal::IoStatus configure(const dss::hal::LineSettings&) override { return dss::hal::IoStatus::kOk; }
  void discard_input() override {}
  std::vector<std::uint8_t> bytes;
  bool refuse = false;
};

TEST(PacedPort, OneByteAtATimeGapApartInOrder) {
  RecordingPort inner;
  dss::tools::PacedPort port(inner, 400);
  const std::uint8_t msg[] = {1, 2, 3};
  EXPECT_EQ(port.write(msg).count, 3u);
  EXPECT_TRUE(inner.bytes.empty());
  port.pump(1000);
  port.pump(1000);
  port.pump(1399);
  EXPECT_EQ(inner.bytes, (std::vector<std::uint8_t>{1}));
  port.pump(1400);
  EXPECT_EQ(inner.bytes, (std::vector<std::uint8_t>{1, 2}));
  port.pump(5000);
  port.pump(5000);
  EXPECT_EQ(inner.bytes, (std::vector<std::uint8_t>{1, 2, 3}));
  EXPECT_EQ(port.queued(), 0u);
}

TEST(PacedPort, ARefusedByteWaitsAndAHangUpDropsTheQueue) {
  RecordingPort inner;
  dss::tools::PacedPort port(inner, 100);
  const std::uint8_t msg[] = {7, 8};
  port.write(msg);
  inner.refuse = true;
  port.pump(0);
  EXPECT_EQ(port.queued(), 2u);
  inner.refuse = false;
  port.pump(1);
  EXPECT_EQ(inner.bytes, (std::vector<std::uint8_t>{7}));
  port.clear();
  port.pump(1000);
  EXPECT_EQ(inner.bytes, (std::vector<std::uint8_t>{7}));
}

}  // namespace
