#pragma once
// The live table of `dss hil` and `dss decode` on a terminal: a header, one row per fix line
// (time, position, sigma_geo, error against the truth, stars, sensor health, flags), a status
// line rewritten in place as STATUS lines arrive (ANSI; printed as a line of its own when the
// sensor health changes on a terminal without cursor control), and a summary at the end.
// The formatting functions are pure; LiveTable writes them to a stream.
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

namespace dss::tools {

// Sensor states from the latest STATUS line ("-" until one arrives).
struct SensorStates {
  std::string tracker = "-";
  std::string inclinometer = "-";
};

// Fix counts and error statistics of a run; errors only of valid fixes that carry "error_m".
class FixSummary {
 public:
  void add(const nlohmann::ordered_json& fix);
  int fixes() const { return fixes_; }
  int valid() const { return valid_; }
  int with_error() const { return with_error_; }
  int within_3_sigma() const { return within_; }
  double rms_error_m() const;
  double worst_sigma_ratio() const { return worst_ratio_; }  // max error_m / sigma_geo_m
  // "40 fixes, 38 valid; RMS error 96.4 m; worst 1.93 sigma; 38 of 38 within 3 sigma (100 %)"
  std::string text() const;

 private:
  int fixes_ = 0, valid_ = 0, with_error_ = 0, within_ = 0;
  double sum_sq_m2_ = 0.0, worst_ratio_ = 0.0;
};

std::string table_header();
// Short names of the fix's flags ("outliers,default-cal,ill-cond,stale,moving"), "-" if none;
// an invalid fix adds "no fix: <its error>".
std::string fix_flags_text(const nlohmann::ordered_json& fix);
// One row; `number` counts the fixes from 1. Columns without a value (an invalid fix's position,
// the error of a run without truth) show "-".
std::string table_row(int number, const nlohmann::ordered_json& fix, const SensorStates& health);
// One line of a STATUS line: uptime, sensor states, fix counters, link errors, loop time, last error.
std::string status_text(const nlohmann::ordered_json& status);
// A line for an ack, nak or settings line ("" for those not worth a line: acks).
std::string event_text(const nlohmann::ordered_json& line);

struct TableStyle {
  bool ansi = false;        // cursor control and colour (a terminal that is not TERM=dumb)
  bool status_line = true;  // show STATUS lines (in place, or on change without ANSI)
  int width = 0;            // columns for the status line (0: the terminal's, asked at each redraw)
};

// The style for a stream: ANSI when it is a terminal and TERM is set and not "dumb".
TableStyle terminal_style(std::FILE* out);

class LiveTable {
 public:
  LiveTable(std::FILE* out, TableStyle style) : out_(out), style_(style) {}
  // Any decoded line: fix lines become rows, status lines update the health and the status line.
  void add(const nlohmann::ordered_json& line);
  // A message for stderr, written without breaking the status line.
  void note(const std::string& message);
  // Erases the status line and draws it no more: what others write to the terminal from here on
  // (a child process stopping) does not land inside it.
  void freeze();
  // Clears the status line and prints the summary.
  void finish(const FixSummary& summary);

 private:
  void print_line(const std::string& text, const char* colour);
  void clear_status();
  void draw_status();
  std::FILE* out_;
  TableStyle style_;
  SensorStates health_;
  std::string status_;       // the status line drawn below the table (ANSI)
  std::string last_states_;  // health as last printed without ANSI
  bool header_done_ = false, status_drawn_ = false, frozen_ = false;
  int rows_ = 0;
};

}  // namespace dss::tools
