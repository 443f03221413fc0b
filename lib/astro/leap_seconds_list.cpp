#include "astro/leap_seconds_list.hpp"

#include <cstdint>

namespace dss::astro {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// Reads an unsigned decimal integer starting at pos (after blanks); false if none.
bool read_uint(std::string_view s, std::size_t& pos, std::int64_t& out) {
  while (pos < s.size() && is_space(s[pos])) ++pos;
  std::size_t start = pos;
  std::int64_t v = 0;
  while (pos < s.size() && s[pos] >= '0' && s[pos] <= '9') {
    if (v > (INT64_MAX - 9) / 10) return false;
    v = v * 10 + (s[pos] - '0');
    ++pos;
  }
  if (pos == start) return false;
  out = v;
  return true;
}

bool rest_is_comment(std::string_view s, std::size_t pos) {
  while (pos < s.size() && is_space(s[pos])) ++pos;
  return pos == s.size() || s[pos] == '#';
}

}  // namespace

LeapSecondsParseResult parse_leap_seconds_list(std::string_view text, LeapSecondTable& table) {
  LeapSecondsParseResult r;
  LeapSecondEntry entries[LeapSecondTable::kCapacity];
  int n = 0;
  std::int64_t expires = 0;
  int line_no = 0;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(begin, end - begin);
    ++line_no;
    std::size_t pos = 0;
    while (pos < line.size() && is_space(line[pos])) ++pos;
    if (pos < line.size()) {
      if (line[pos] == '#') {
        if (line.size() > pos + 1 && line[pos + 1] == '@') {
          std::size_t p = pos + 2;
          std::int64_t ntp = 0;
          if (!read_uint(line, p, ntp) || !rest_is_comment(line, p)) {
            r.status = Status::kInvalidInput;
            r.error_line = line_no;
            return r;
          }
          expires = ntp - kNtpMinusPosixS;
        }
      } else {
        std::int64_t ntp = 0, dat = 0;
        if (!read_uint(line, pos, ntp) || !read_uint(line, pos, dat) ||
            !rest_is_comment(line, pos) || dat > 1000 || n >= LeapSecondTable::kCapacity) {
          r.status = n >= LeapSecondTable::kCapacity ? Status::kTooManyStars : Status::kInvalidInput;
          r.error_line = line_no;
          return r;
        }
        entries[n++] = LeapSecondEntry{ntp - kNtpMinusPosixS, static_cast<std::int32_t>(dat)};
      }
    }
    if (end == text.size()) break;
    begin = end + 1;
  }
  LeapSecondTable parsed;
  const Status st = parsed.assign(std::span<const LeapSecondEntry>(entries, static_cast<std::size_t>(n)), expires);
  if (st != Status::kOk) {
    r.status = st;
    r.error_line = line_no;
    return r;
  }
  table = parsed;
  r.entries = n;
  return r;
}

}  // namespace dss::astro
