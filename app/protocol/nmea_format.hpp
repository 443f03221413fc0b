#pragma once
// Allocation-free number formatting for NMEA sentences (docs/nmea.md). The firmware cannot use
// printf for floating point (newlib-nano's pulls in the allocator), so fixed-point decimals are
// formatted by hand, digit-exact with glibc's "%.*f": the exact binary value of the double,
// rounded half to even.
#include <cstddef>
#include <cstdint>

namespace dss::protocol::nmea {

// Appends characters to a caller's buffer; a write past the end sets a sticky failure flag.
class TextWriter {
 public:
  TextWriter(char* out, std::size_t capacity) : out_(out), capacity_(capacity) {}
  void put(char c) {
    if (size_ < capacity_) out_[size_++] = c;
    else ok_ = false;
  }
  void put(const char* s) {
    while (*s) put(*s++);
  }
  std::size_t size() const { return size_; }
  bool ok() const { return ok_; }
  const char* data() const { return out_; }

 private:
  char* out_;
  std::size_t capacity_;
  std::size_t size_ = 0;
  bool ok_ = true;
};

// x * 10^decimals rounded to the nearest integer, half to even, from the exact product (what
// "%.*f" prints). False when x is not finite or |x| * 10^decimals >= 2^52.
bool scaled_round(double x, int decimals, std::int64_t& out);

// `value` in decimal with at least `width` digits (leading zeros).
void put_uint(TextWriter& w, std::uint64_t value, int width = 1);

// Like "%.*f" (0 <= decimals <= 9): sign for negative values and -0.0, integer digits, point,
// decimals. False (nothing written) when scaled_round refuses x.
bool put_fixed(TextWriter& w, double x, int decimals);

}  // namespace dss::protocol::nmea
