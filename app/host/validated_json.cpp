#include "host/validated_json.hpp"

#include <cstdio>
#include <iterator>
#include <set>
#include <vector>

namespace dss::host {

namespace {

using nlohmann::json;

// Walks the text for the parser and counts the newlines it has consumed, so that a key's line is
// known when the parser reports the key (the lexer reads no further than the key's closing quote).
struct LineCountingIterator {
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  const char* p = nullptr;
  int* line = nullptr;

  reference operator*() const { return *p; }
  LineCountingIterator& operator++() {
    if (*p == '\n') ++*line;
    ++p;
    return *this;
  }
  LineCountingIterator operator++(int) {
    LineCountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const LineCountingIterator& o) const { return p == o.p; }
  bool operator!=(const LineCountingIterator& o) const { return p != o.p; }
};

// Builds the document (nlohmann's own DOM builder) and checks what the plain parser lets through.
class CheckingSax final : public nlohmann::json_sax<json> {
 public:
  CheckingSax(json& out, KeyLines* lines, const int& line, std::size_t max_depth)
      : dom_(out, false), lines_(lines), line_(line), max_depth_(max_depth) {}

  const std::string& error() const { return error_; }

  bool null() override { return dom_.null(); }
  bool boolean(bool v) override { return dom_.boolean(v); }
  bool number_integer(number_integer_t v) override { return dom_.number_integer(v); }
  bool number_unsigned(number_unsigned_t v) override { return dom_.number_unsigned(v); }
  bool number_float(number_float_t v, const string_t& s) override { return dom_.number_float(v, s); }
  bool string(string_t& v) override { return dom_.string(v); }
  bool binary(binary_t& v) override { return dom_.binary(v); }
  bool start_object(std::size_t n) override { return open(true) && dom_.start_object(n); }
  bool start_array(std::size_t n) override { return open(false) && dom_.start_array(n); }
  bool end_object() override {
    levels_.pop_back();
    return dom_.end_object();
  }
  bool end_array() override {
    levels_.pop_back();
    return dom_.end_array();
  }
  bool key(string_t& k) override {
    Level& top = levels_.back();
    if (!top.keys.insert(k).second) {
      error_ = "line " + std::to_string(line_) + ": duplicate key \"" + printable(k) + "\" " +
               (top.path.empty() ? std::string("at the top level") : "in " + top.path);
      return false;
    }
    top.last_key = k;
    if (lines_) lines_->emplace(top.path.empty() ? k : top.path + "." + k, line_);
    return dom_.key(k);
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& ex) override {
    std::string what = ex.what();
    // Drop "[json.exception.parse_error.101] " and the parser's own position: ours is better.
    if (const auto close = what.find("] "); what.rfind("[json.exception.", 0) == 0 && close != std::string::npos)
      what.erase(0, close + 2);
    if (const auto at = what.find(" at line "); at != std::string::npos) {
      const auto colon = what.find(": ", at);
      if (colon != std::string::npos) what.erase(at, colon - at);
    }
    error_ = "line " + std::to_string(line_) + ": not valid JSON: " + printable(what);
    return false;
  }

 private:
  struct Level {
    std::string path;      // "calibration", "stars[]"; "" at the top
    bool object = false;
    std::string last_key;  // object: the key whose value comes next
    std::set<std::string> keys;
  };

  bool open(bool object) {
    if (levels_.size() >= max_depth_) {
      error_ = "line " + std::to_string(line_) + ": nested deeper than " +
               std::to_string(max_depth_) + " levels";
      return false;
    }
    std::string path;
    if (!levels_.empty()) {
      const Level& top = levels_.back();
      path = top.object ? (top.path.empty() ? top.last_key : top.path + "." + top.last_key)
                        : top.path + "[]";
    }
    levels_.push_back(Level{path, object, {}, {}});
    return true;
  }

  nlohmann::detail::json_sax_dom_parser<json> dom_;
  KeyLines* lines_;
  const int& line_;
  std::size_t max_depth_;
  std::vector<Level> levels_;
  std::string error_;
};

// Length of the valid UTF-8 sequence at s[i] (RFC 3629: no overlongs, no surrogates), 0 if none.
std::size_t utf8_sequence(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  std::size_t n = 0;
  unsigned lo = 0x80, hi = 0xBF;
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) n = 2;
  else if (c >= 0xE0 && c <= 0xEF) n = 3, lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
  else if (c >= 0xF0 && c <= 0xF4) n = 4, lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
  else return 0;
  if (i + n > s.size()) return 0;
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
  return n;
}

}  // namespace

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_sequence(text, i);
    const auto c = static_cast<unsigned char>(text[i]);
    if (n == 0 || (n == 1 && (c < 0x20 || c == 0x7F))) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
      ++i;
    } else {
      out.append(text.substr(i, n));
      i += n;
    }
  }
  return out;
}

JsonParseResult parse_json_checked(std::string_view text, json& out, KeyLines* key_lines,
                                   int first_line, std::size_t max_depth) {
  JsonParseResult r;
  int line = first_line;
  CheckingSax sax(out, key_lines, line, max_depth);
  const LineCountingIterator begin{text.data(), &line};
  const LineCountingIterator end{text.data() + text.size(), &line};
  try {
    r.ok = json::sax_parse(begin, end, &sax);
  } catch (const json::exception& e) {
    // The DOM builder's own limits (e.g. an object too large to index): still an input error.
    r.ok = false;
    r.error = "line " + std::to_string(line) + ": not valid JSON: " + printable(e.what());
    return r;
  }
  if (!r.ok) r.error = sax.error().empty() ? "not valid JSON" : sax.error();
  return r;
}

}  // namespace dss::host
