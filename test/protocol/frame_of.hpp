#pragma once
// A decoded frame over a test's payload bytes, as the command receiver hands it on.
#include <cstdint>
#include <vector>

#include "protocol/frame.hpp"

namespace dss::protocol::test {

using Bytes = std::vector<std::uint8_t>;

inline Frame frame_of(std::uint8_t id, const Bytes& payload) {
  Frame f;
  f.message_id = id;
  f.sequence = 1;
  f.payload = payload.data();
  f.payload_size = payload.size();
  return f;
}

}  // namespace dss::protocol::test
