#pragma once
// Emulated Tuff Tilt Digital ("D801"): the command set and reply formats of d801_wire.hpp. Power-on
// state [emulator's choice]: echo on, SIM format, polled. XYC0 / XYC1 / XYC2 start continuous
// output at 1 / 4 / 10 lines per second [assumed rates]. Keeps a log of every reading it sent.
#include <string>
#include <vector>

#include "emulators/device.hpp"
#include "emulators/scene.hpp"
#include "tufftilt/d801_parser.hpp"

namespace dss::emu {

struct SentTilt {
  double x_deg, y_deg, temp_c;  // as printed (3 decimals)
};

class TiltDevice final : public Device {
 public:
  explicit TiltDevice(SceneModel& scene, std::string id = "99", std::string serial = "N1212")
      : scene_(scene), id_(std::move(id)), serial_(std::move(serial)) {}
  void on_byte(std::uint8_t b, std::uint64_t now_us) override;
  void tick(std::uint64_t now_us) override;

  std::uint64_t latency_us = 20'000;  // averaging time before an XY reply
  bool echo = true;
  tufftilt::D801Format format = tufftilt::D801Format::kSim;
  std::uint64_t continuous_period_us = 0;  // 0: polled
  std::vector<SentTilt> sent_log;

  // One reply line (with CR LF) for a reading, as the unit prints it.
  static std::string format_reading(tufftilt::D801Format f, double x_deg, double y_deg, double temp_c,
                                    const std::string& serial);

 private:
  void command(const std::string& line, std::uint64_t now_us);
  void send_line(const std::string& s, std::uint64_t due_us, bool reading);
  void send_reading(std::uint64_t now_us, std::uint64_t due_us);

  SceneModel& scene_;
  std::string id_, serial_;
  std::string line_;
  std::uint64_t next_continuous_us_ = 0;
};

}  // namespace dss::emu
