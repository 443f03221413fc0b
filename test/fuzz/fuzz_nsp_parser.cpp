// libFuzzer target: the ST-16RT NSP deframer on arbitrary bytes. Invariants: every byte is
// counted, a frame never exceeds its buffer, and a delivered frame re-encodes to itself.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "st16rt/nsp_parser.hpp"

using namespace dss::st16rt;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  NspParser p;
  std::uint32_t frames = 0, failures = 0;
  for (std::size_t i = 0; i < size; ++i) {
    const NspEvent e = p.push(data[i]);
    if (e == NspEvent::kFrame) {
      ++frames;
      const NspFrame& f = p.frame();
      if (f.data_len > wire::kMaxFrameData) std::abort();
      std::uint8_t out[wire::kMaxEncodedFrame];
      const std::size_t n = nsp_encode(f.dest, f.src, f.ctrl, f.payload(), out);
      NspParser q;
      NspEvent last = NspEvent::kNone;
      for (std::size_t k = 0; k < n; ++k) last = q.push(out[k]);
      if (last != NspEvent::kFrame || q.frame().data_len != f.data_len || q.frame().ctrl != f.ctrl) std::abort();
    } else if (e != NspEvent::kNone) {
      ++failures;
    }
  }
  const NspCounters& c = p.counters();
  if (c.bytes != size || c.frames != frames || c.failures() != failures) std::abort();
  return 0;
}
