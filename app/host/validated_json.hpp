#pragma once
// The one JSON reader of every host input (configuration, observation log lines): a strict
// parse (duplicate keys, nesting deeper than a limit, numbers that overflow a double and bytes
// that are not UTF-8 are errors, never exceptions that escape) and error strings that are safe to
// print or to quote inside a JSON output line. See docs/host-inputs.md.
#include <cstddef>
#include <map>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace dss::host {

// Deepest nesting of objects/arrays any host input needs is 3 (a log's stars[i].v); the limit
// leaves room for files that carry more, and bounds the memory a hostile line can claim.
inline constexpr std::size_t kMaxJsonDepth = 16;

// Key path ("calibration.T_cal_c"; array elements as "stars[]") -> 1-based line of the key.
using KeyLines = std::map<std::string, int>;

struct JsonParseResult {
  bool ok = false;
  std::string error;  // safe text (see printable); empty when ok
};

// Parses `text` into `out`. On failure `out` is unspecified and the error says what and where
// ("line 3: duplicate key \"dt_s\" in calibration", "nesting deeper than 16", ...). Line numbers
// count from `first_line` (a log line passes its own number).
JsonParseResult parse_json_checked(std::string_view text, nlohmann::json& out,
                                   KeyLines* key_lines = nullptr, int first_line = 1,
                                   std::size_t max_depth = kMaxJsonDepth);

// `text` with every byte that is not part of valid UTF-8, and every control character, written
// as \xNN: safe on a terminal and inside a JSON string.
std::string printable(std::string_view text);

}  // namespace dss::host
