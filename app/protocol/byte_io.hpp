#pragma once
// Little-endian field writer and reader over a caller's buffer, bounds-checked: a write past the
// end or a read past the data sets a sticky failure flag instead of touching memory. Used by every
// message of the frame protocol and by the settings record, so the layout rules live in one place.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace dss::protocol {

class ByteWriter {
 public:
  ByteWriter(std::uint8_t* data, std::size_t capacity) : data_(data), capacity_(capacity) {}

  void u8(std::uint8_t v) { put(v, 1); }
  void u16(std::uint16_t v) { put(v, 2); }
  void u32(std::uint32_t v) { put(v, 4); }
  void u64(std::uint64_t v) { put(v, 8); }
  void i64(std::int64_t v) { put(static_cast<std::uint64_t>(v), 8); }
  void f32(float v) { put(std::bit_cast<std::uint32_t>(v), 4); }
  void f64(double v) { put(std::bit_cast<std::uint64_t>(v), 8); }
  // The same by type, so one field list can drive both a writer and a reader (see messages.cpp).
  void field(std::uint8_t v) { u8(v); }
  void field(std::uint16_t v) { u16(v); }
  void field(std::uint32_t v) { u32(v); }
  void field(std::uint64_t v) { u64(v); }
  void field(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void field(std::int64_t v) { i64(v); }
  void field(float v) { f32(v); }
  void field(double v) { f64(v); }

  std::size_t size() const { return size_; }
  bool ok() const { return ok_; }

 private:
  void put(std::uint64_t v, std::size_t n) {
    if (!ok_ || capacity_ - size_ < n) {
      ok_ = false;
      return;
    }
    for (std::size_t i = 0; i < n; ++i) data_[size_ + i] = static_cast<std::uint8_t>(v >> (8u * i));
    size_ += n;
  }
  std::uint8_t* data_;
  std::size_t capacity_;
  std::size_t size_ = 0;
  bool ok_ = true;
};

class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::uint8_t u8() { return static_cast<std::uint8_t>(get(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(get(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(get(4)); }
  std::uint64_t u64() { return get(8); }
  std::int64_t i64() { return static_cast<std::int64_t>(get(8)); }
  float f32() { return std::bit_cast<float>(static_cast<std::uint32_t>(get(4))); }
  double f64() { return std::bit_cast<double>(get(8)); }
  void field(std::uint8_t& v) { v = u8(); }
  void field(std::uint16_t& v) { v = u16(); }
  void field(std::uint32_t& v) { v = u32(); }
  void field(std::uint64_t& v) { v = u64(); }
  void field(std::int32_t& v) { v = static_cast<std::int32_t>(u32()); }
  void field(std::int64_t& v) { v = i64(); }
  void field(float& v) { v = f32(); }
  void field(double& v) { v = f64(); }

  bool ok() const { return ok_; }
  std::size_t remaining() const { return size_ - pos_; }
  // True when every byte was consumed and no read failed: the exact-length check of a message.
  bool done() const { return ok_ && pos_ == size_; }

 private:
  std::uint64_t get(std::size_t n) {
    if (!ok_ || size_ - pos_ < n) {
      ok_ = false;
      return 0;
    }
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(data_[pos_ + i]) << (8u * i);
    pos_ += n;
    return v;
  }
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace dss::protocol
