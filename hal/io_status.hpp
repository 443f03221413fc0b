#pragma once
// Status of one HAL operation. Errors are values; "nothing yet" (kNoData, kWouldBlock) is kept
// apart from failures so that a polled caller can tell "try again on the next poll" from
// "something is wrong". Shared by every backend (mcu, posix, libusb, fake).
#include <cstddef>
#include <cstdint>

namespace dss::hal {

enum class IoStatus : std::uint8_t {
  kOk = 0,          // done (a read or write may still have moved fewer bytes than asked)
  kNoData,          // read: no byte has arrived yet (not a failure)
  kWouldBlock,      // write: the transmit side is full, nothing was taken (not a failure)
  kDisconnected,    // the device went away (USB unplug, pty closed, socket reset); the backend
                    // keeps trying to reopen it and returns kOk again once it is back
  kTimeout,         // a bounded wait elapsed (backends that must wait, e.g. USB control requests)
  kInvalidArgument, // bad parameters (zero baud, unknown block, oversized payload)
  kUnsupported,     // the backend cannot do this (e.g. 7E1 on a UART that only does 8N1)
  kError,           // any other I/O failure (errno, libusb error, hardware fault)
};

constexpr const char* to_string(IoStatus s) {
  switch (s) {
    case IoStatus::kOk: return "ok";
    case IoStatus::kNoData: return "no data";
    case IoStatus::kWouldBlock: return "would block";
    case IoStatus::kDisconnected: return "disconnected";
    case IoStatus::kTimeout: return "timeout";
    case IoStatus::kInvalidArgument: return "invalid argument";
    case IoStatus::kUnsupported: return "unsupported";
    case IoStatus::kError: return "I/O error";
  }
  return "unknown";
}

// True for the two "nothing to do yet" outcomes.
constexpr bool is_transient(IoStatus s) {
  return s == IoStatus::kNoData || s == IoStatus::kWouldBlock;
}

// Result of a read or write: the status and how many bytes moved. `count` is 0 unless status is
// kOk (a failure moves nothing).
struct IoResult {
  IoStatus status = IoStatus::kOk;
  std::size_t count = 0;

  constexpr bool ok() const { return status == IoStatus::kOk; }
};

}  // namespace dss::hal
