#pragma once
// Emulated ST-16RT: answers NSP commands on the wire exactly as st16rt_wire.hpp describes
// (PING, INIT: ACK; READ FILE of the result file: the multi-frame result; anything else: NAK),
// with the scene's attitude, stars and time stamp. Keeps a log of every result it sent.
#include <vector>

#include "emulators/device.hpp"
#include "emulators/scene.hpp"
#include "st16rt/nsp_parser.hpp"

namespace dss::emu {

class St16Device final : public Device {
 public:
  explicit St16Device(SceneModel& scene, std::uint8_t address = st16rt::wire::kDefaultTrackerAddress)
      : scene_(scene), address_(address) {}
  void on_byte(std::uint8_t b, std::uint64_t now_us) override;

  std::uint64_t latency_us = 5'000;  // command to first reply byte
  std::vector<st16rt::TrackerResult> sent_log;
  const st16rt::NspCounters& link() const { return parser_.counters(); }

 private:
  void reply(const st16rt::NspFrame& cmd, bool ack, std::span<const std::uint8_t> data,
             std::vector<std::uint8_t>& out, bool final_frame = true);
  SceneModel& scene_;
  std::uint8_t address_;
  st16rt::NspParser parser_;
};

// Splits a result record into its reply frames (fragment index first), appended to `out`.
void append_result_frames(std::uint8_t dest, std::uint8_t src, bool b_bit,
                          std::span<const std::uint8_t> record, std::vector<std::uint8_t>& out);

}  // namespace dss::emu
