// Stand-in for libFuzzer's driver when the compiler has none (g++): runs the target on every
// file named on the command line, then on `DSS_FUZZ_RUNS` (default 20000) pseudo-random inputs
// built from valid frames with mutations, so the target is exercised in every ordinary test run.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "protocol/commands.hpp"
#include "protocol/frame.hpp"
#include "protocol/settings.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::FILE* f = std::fopen(argv[i], "rb");
    if (!f) {
      std::fprintf(stderr, "cannot open %s\n", argv[i]);
      return 1;
    }
    std::vector<std::uint8_t> buf;
    int c;
    while ((c = std::fgetc(f)) != EOF) buf.push_back(static_cast<std::uint8_t>(c));
    std::fclose(f);
    LLVMFuzzerTestOneInput(buf.data(), buf.size());
  }
  const char* env = std::getenv("DSS_FUZZ_RUNS");
  const long runs = env ? std::atol(env) : 20000;
  std::mt19937_64 rng(1234);
  using namespace dss::protocol;
  // Seeds: every command id with the payload of a valid settings group, and random payloads.
  std::uint8_t payload[kMaxPayload];
  Settings s;
  for (long r = 0; r < runs; ++r) {
    std::vector<std::uint8_t> input;
    const int frames = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < frames; ++k) {
      const auto id = static_cast<std::uint8_t>(0x10 + rng() % 18);
      std::size_t n = 0;
      switch (id) {
        case kCmdSetEop: n = encode_group(s.eop, payload, sizeof payload); break;
        case kCmdSetAtmosphere: n = encode_group(s.atmosphere, payload, sizeof payload); break;
        case kCmdSetCalibration: n = encode_group(s.calibration, payload, sizeof payload); break;
        case kCmdSetBatch: n = encode_group(s.batch, payload, sizeof payload); break;
        case kCmdSetNoise: n = encode_group(s.noise, payload, sizeof payload); break;
        case kCmdSetMount: n = encode_group(s.mount, payload, sizeof payload); break;
        case kCmdSetLimits: n = encode_group(s.limits, payload, sizeof payload); break;
        case kCmdSetDeflection: n = encode_group(s.deflection, payload, sizeof payload); break;
        case kCmdSetNmea: n = encode_group(s.nmea, payload, sizeof payload); break;
        case kCmdSetBody: n = encode_group(s.body, payload, sizeof payload); break;
        case kCmdSetTime: n = encode_set_time(1700000000000000LL, payload, sizeof payload); break;
        default: n = rng() % 64; for (std::size_t i = 0; i < n; ++i) payload[i] = static_cast<std::uint8_t>(rng());
      }
      // Mutate a few payload bytes before framing (valid CRC, bad values) ...
      const int value_flips = static_cast<int>(rng() % 3);
      for (int m = 0; m < value_flips && n > 0; ++m) payload[rng() % n] ^= static_cast<std::uint8_t>(rng());
      std::uint8_t wire[kMaxWireSize];
      const std::size_t nw = encode_frame(id, static_cast<std::uint16_t>(rng()), payload, n, wire, sizeof wire);
      input.insert(input.end(), wire, wire + nw);
    }
    // ... and a few wire bytes after (framing and CRC errors).
    const int wire_flips = static_cast<int>(rng() % 3);
    for (int m = 0; m < wire_flips && !input.empty(); ++m) input[rng() % input.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    LLVMFuzzerTestOneInput(input.data(), input.size());
  }
  std::printf("fuzz replay: %ld inputs, no invariant broken\n", runs);
  return 0;
}
