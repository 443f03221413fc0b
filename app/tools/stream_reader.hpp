#pragma once
// Reads a byte stream (a file, a FIFO, a serial port, stdin) to its end, or with `follow` like
// `tail -f`: at the end it waits for more (a growing file, a FIFO whose writer comes back) until
// SIGINT or SIGTERM.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace dss::tools {

// A serial port read as it is set would have its bytes changed (line editing, CR to NL): set it
// raw, its baud rate kept (stty sets that). Other streams are left alone. False with `error` on failure.
bool make_raw_if_tty(int fd, std::string& error);

enum class StreamEnd { kEndOfStream, kInterrupted, kError };

StreamEnd read_stream(int fd, bool follow,
                      const std::function<void(const std::uint8_t*, std::size_t)>& on_bytes,
                      std::string& error);

}  // namespace dss::tools
