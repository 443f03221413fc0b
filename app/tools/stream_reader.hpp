#pragma once
// Reads a byte stream (a file, a FIFO, a serial port, stdin) to its end, or with `follow` like
// `tail -f`: at the end it waits for more (a growing file, a FIFO whose writer comes back) until
// SIGINT or SIGTERM.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace dss::tools {

enum class StreamEnd { kEndOfStream, kInterrupted, kError };

StreamEnd read_stream(int fd, bool follow, const std::function<void(const std::uint8_t*, std::size_t)>& on_bytes,
                      std::string& error);

}  // namespace dss::tools
