#include "tools/fix_table.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <cmath>
#include <cstdarg>
#include <cstdlib>
#include <cstring>

namespace dss::tools {

namespace {

// One row layout for the header and every fix, so the columns line up.
constexpr const char* kRowFormat = "%4s  %-12s  %11s  %11s  %8s  %8s  %7s  %4s  %5s  %-7s  %-7s  %s";

std::string printf_string(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string printf_string(const char* format, ...) {
  char buf[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}

bool has_number(const nlohmann::ordered_json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number();
}

std::string number_or_dash(const nlohmann::ordered_json& j, const char* key, const char* format) {
  return has_number(j, key) ? printf_string(format, j[key].get<double>()) : "-";
}

bool flag(const nlohmann::ordered_json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_boolean() && it->get<bool>();
}

// "04:12:00.000" from "2021-06-01T04:12:00.000Z" (milliseconds are enough to tell rows apart).
std::string time_of_day(const nlohmann::ordered_json& fix) {
  const auto it = fix.find("t");
  if (it == fix.end() || !it->is_string()) return "-";
  const std::string t = it->get<std::string>();
  const auto tpos = t.find('T');
  if (tpos == std::string::npos) return t;
  return t.substr(tpos + 1, 12);
}

std::string state_of(const nlohmann::ordered_json& status, const char* sensor) {
  const auto it = status.find(sensor);
  if (it == status.end() || !it->is_object() || !it->contains("state")) return "-";
  return (*it)["state"].get<std::string>();
}

std::string count(const nlohmann::ordered_json& j, const char* key) {
  return has_number(j, key) ? std::to_string(j[key].get<long long>()) : "?";
}

}  // namespace

void FixSummary::add(const nlohmann::ordered_json& fix) {
  ++fixes_;
  if (!flag(fix, "valid")) return;
  ++valid_;
  if (!has_number(fix, "error_m")) return;
  const double e = fix["error_m"].get<double>();
  ++with_error_;
  sum_sq_m2_ += e * e;
  if (flag(fix, "within_3_sigma")) ++within_;
  const double sigma = has_number(fix, "sigma_geo_m") ? fix["sigma_geo_m"].get<double>() : 0.0;
  if (sigma > 0.0) worst_ratio_ = std::max(worst_ratio_, e / sigma);
}

double FixSummary::rms_error_m() const { return with_error_ > 0 ? std::sqrt(sum_sq_m2_ / with_error_) : 0.0; }

std::string FixSummary::text() const {
  std::string s = printf_string("%d fixes, %d valid", fixes_, valid_);
  if (with_error_ == 0) return s + (valid_ > 0 ? "; no truth to measure the error against" : "");
  return s + printf_string("; RMS error %.1f m; worst %.2f sigma; %d of %d within 3 sigma (%.0f %%)",
                           rms_error_m(), worst_ratio_, within_, with_error_, 100.0 * within_ / with_error_);
}

std::string table_header() {
  return printf_string(kRowFormat, "#", "time UTC", "lat deg", "lon deg", "sigma m", "error m", "err/sig",
                       "3sig", "stars", "tracker", "incl", "flags");
}

std::string fix_flags_text(const nlohmann::ordered_json& fix) {
  static constexpr struct {
    const char* key;
    const char* name;
  } kFlags[] = {{"outliers_rejected", "outliers"},
                {"default_calibration", "default-cal"},
                {"ill_conditioned", "ill-cond"},
                {"stale", "stale"},
                {"moving", "moving"}};
  std::string s;
  for (const auto& f : kFlags) {
    if (!flag(fix, f.key)) continue;
    if (!s.empty()) s += ',';
    s += f.name;
  }
  if (!flag(fix, "valid")) {
    if (!s.empty()) s += ' ';
    s += "no fix";
    const auto it = fix.find("error");
    if (it != fix.end() && it->is_string()) s.append(": ").append(it->get<std::string>());
  }
  return s.empty() ? "-" : s;
}

std::string table_row(int number, const nlohmann::ordered_json& fix, const SensorStates& health) {
  const bool valid = flag(fix, "valid");
  const bool with_error = valid && has_number(fix, "error_m") && has_number(fix, "sigma_geo_m") &&
                          fix["sigma_geo_m"].get<double>() > 0.0;
  const std::string ratio =
      with_error ? printf_string("%.2f", fix["error_m"].get<double>() / fix["sigma_geo_m"].get<double>())
                 : "-";
  const auto within = fix.find("within_3_sigma");
  const bool judged = valid && within != fix.end() && within->is_boolean();
  const std::string in3 = !judged ? "-" : within->get<bool>() ? "yes" : "NO";
  const auto none = nlohmann::ordered_json::object();
  const auto& v = valid ? fix : none;  // an invalid fix's position fields mean nothing
  return printf_string(
      kRowFormat, std::to_string(number).c_str(), time_of_day(fix).c_str(),
      number_or_dash(v, "lat_deg", "%.6f").c_str(), number_or_dash(v, "lon_deg", "%.6f").c_str(),
      number_or_dash(v, "sigma_geo_m", "%.1f").c_str(), number_or_dash(v, "error_m", "%.1f").c_str(),
      ratio.c_str(), in3.c_str(), has_number(fix, "n_stars") ? count(fix, "n_stars").c_str() : "-",
      health.tracker.c_str(), health.inclinometer.c_str(), fix_flags_text(fix).c_str());
}

std::string status_text(const nlohmann::ordered_json& s) {
  std::string t = printf_string("up %.1f s", has_number(s, "uptime_s") ? s["uptime_s"].get<double>() : 0.0);
  if (!flag(s, "time_set")) t += ", time not set";
  if (flag(s, "moving")) t += ", moving";
  if (flag(s, "settling")) t += ", settling";
  if (flag(s, "storage_fault")) t += ", STORAGE FAULT";
  t += " | tracker " + state_of(s, "tracker") + ", incl " + state_of(s, "inclinometer");
  t += " | fixes " + count(s, "fixes_sent") + " sent, " + count(s, "fixes_invalid") + " invalid, " +
       count(s, "fixes_stale") + " stale, " + count(s, "fixes_held") + " held";
  t += " | link " + count(s, "link_bad_frames") + " bad, " + count(s, "link_tx_dropped") + " dropped";
  t += " | loop max " + count(s, "loop_max_us") + " us";
  const auto e = s.find("last_error");
  if (e != s.end() && e->is_object() && e->value("source", "none") != "none") {
    t += " | last error " + e->value("source", "?") + " " + count(*e, "code") +
         printf_string(" at %.1f s",
                       has_number(*e, "uptime_ms") ? (*e)["uptime_ms"].get<double>() * 1e-3 : 0.0);
  }
  return t;
}

std::string event_text(const nlohmann::ordered_json& line) {
  const std::string type = line.value("type", "");
  if (type == "nak") {
    std::string t =
        printf_string("NAK of command 0x%02llX (seq %s): %s",
                      has_number(line, "command") ? line["command"].get<unsigned long long>() : 0ull,
                      count(line, "command_seq").c_str(), line.value("reason", "?").c_str());
    if (has_number(line, "field")) t += ", field " + count(line, "field");
    return t;
  }
  if (type == "settings") {
    std::string t =
        std::string("settings read back: calibration ") + (flag(line, "calibration_set") ? "set" : "default");
    const auto n = line.find("noise");
    if (n != line.end() && n->is_object() && has_number(*n, "sigma_star_arcsec") &&
        has_number(*n, "sigma_incl_arcsec"))
      t += printf_string(", noise %.2f\"/%.2f\"", (*n)["sigma_star_arcsec"].get<double>(),
                         (*n)["sigma_incl_arcsec"].get<double>());
    const auto b = line.find("batch");
    if (b != line.end() && b->is_object() && has_number(*b, "frames_per_fix"))
      t += ", " + count(*b, "frames_per_fix") + ((*b)["frames_per_fix"] == 1 ? " frame" : " frames") +
           " per fix";
    return t;
  }
  if (type == "fault") {  // a failed DSS_ASSERT (docs/faults.md)
    const auto a = line.find("assert");
    if (a == line.end() || !a->is_object()) return "FAULT";
    const std::string file = a->value("file", "");
    return "FAULT: assert failed at " + (file.empty() ? a->value("file_id", "?") : file) + ":" +
           count(*a, "line") + " (value " + count(*a, "value") + "), safe state until the watchdog resets";
  }
  return "";
}

TableStyle terminal_style(std::FILE* out) {
  TableStyle s;
  const int fd = fileno(out);
  const char* term = std::getenv("TERM");
  s.ansi = isatty(fd) && term && *term && std::strcmp(term, "dumb") != 0;
  const char* no_colour = std::getenv("NO_COLOR");
  s.colour = s.ansi && !(no_colour && *no_colour);
  return s;
}

void LiveTable::add(const nlohmann::ordered_json& line) {
  if (!header_done_) {
    header_done_ = true;
    print_line(table_header(), "1");
  }
  const std::string type = line.value("type", "");
  if (type == "fix") {
    const char* colour = !flag(line, "valid")                                               ? "33"
                         : line.contains("within_3_sigma") && !flag(line, "within_3_sigma") ? "31"
                                                                                            : nullptr;
    print_line(table_row(++rows_, line, health_), colour);
  } else if (type == "status") {
    health_.tracker = state_of(line, "tracker");
    health_.inclinometer = state_of(line, "inclinometer");
    status_ = status_text(line);
    if (!style_.status_line) return;
    if (style_.ansi) {
      clear_status();
      draw_status();
      std::fflush(out_);
      return;
    }
    const std::string states = health_.tracker + health_.inclinometer + (flag(line, "moving") ? "m" : "") +
                               (flag(line, "settling") ? "s" : "");
    if (states != last_states_) print_line("status: " + status_, nullptr);
    last_states_ = states;
  } else if (const std::string text = event_text(line); !text.empty()) {
    print_line("-- " + text, type == "nak" ? "33" : nullptr);
  }
}

void LiveTable::note(const std::string& message) {
  clear_status();
  std::fflush(out_);
  std::fprintf(stderr, "%s\n", message.c_str());
  std::fflush(stderr);
  draw_status();
  std::fflush(out_);
}

void LiveTable::freeze() {
  clear_status();
  std::fflush(out_);
  frozen_ = true;
}

void LiveTable::finish(const FixSummary& summary) {
  clear_status();
  if (style_.ansi && style_.status_line && !status_.empty())
    std::fprintf(out_, "status: %s\n", status_.c_str());  // the last one stays on screen
  std::fprintf(out_, "%s%s%s\n", style_.ansi ? "\033[1m" : "", summary.text().c_str(),
               style_.ansi ? "\033[0m" : "");
  std::fflush(out_);
}

void LiveTable::print_line(const std::string& text, const char* colour) {
  clear_status();
  if (style_.colour && colour)
    std::fprintf(out_, "\033[%sm%s\033[0m\n", colour, text.c_str());
  else
    std::fprintf(out_, "%s\n", text.c_str());
  draw_status();
  std::fflush(out_);
}

void LiveTable::clear_status() {
  if (!status_drawn_) return;
  std::fputs("\r\033[K", out_);
  status_drawn_ = false;
}

void LiveTable::draw_status() {
  if (!style_.ansi || !style_.status_line || status_.empty() || frozen_) return;
  std::string s = "status: " + status_;
  // Wider than the terminal, the line would wrap and "\r" could no longer erase it.
  int width = style_.width;
  winsize ws{};
  if (width == 0 && ::ioctl(fileno(out_), TIOCGWINSZ, &ws) == 0) width = ws.ws_col;  // follows resizes
  if (width > 1 && s.size() >= static_cast<std::size_t>(width)) s.resize(static_cast<std::size_t>(width - 1));
  std::fprintf(out_, "\033[7m%s\033[0m", s.c_str());
  status_drawn_ = true;
}

}  // namespace dss::tools
