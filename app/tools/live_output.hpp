#pragma once
// Where `dss hil` and `dss decode` print the lines they decode: JSON lines when stdout is not a
// terminal or with --json (each line as it comes, flushed), else the live table (fix_table.hpp).
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/fix_table.hpp"

namespace dss::tools {

struct LiveOutputOptions {
  bool json = false;          // JSON lines even on a terminal
  bool quiet_status = false;  // no status lines (the table still takes its sensor health from them)
  bool fixes_only = false;    // fix lines only (JSON; the table shows only fixes and health)
};

class LiveOutput {
 public:
  LiveOutput(std::FILE* out, const char* tool, LiveOutputOptions options);
  bool table() const { return table_ != nullptr; }
  void emit(const nlohmann::ordered_json& line);
  // A message on stderr, "<tool>: <message>", that leaves the table's status line intact.
  void error(const std::string& message);
  // The table's status line erased and no longer drawn (before the firmware is stopped).
  void freeze() {
    if (table_) table_->freeze();
  }
  // The table's summary (nothing in JSON mode: the tools print their own on stderr).
  void finish(const FixSummary& summary);

 private:
  std::FILE* out_;
  std::string tool_;
  LiveOutputOptions options_;
  std::unique_ptr<LiveTable> table_;
};

}  // namespace dss::tools
