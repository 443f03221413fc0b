#include "tools/live_output.hpp"

#include <unistd.h>

namespace dss::tools {

LiveOutput::LiveOutput(std::FILE* out, const char* tool, LiveOutputOptions options)
    : out_(out), tool_(tool), options_(options) {
  if (options.json || !isatty(fileno(out))) return;
  TableStyle style = terminal_style(out);
  style.status_line = !options.quiet_status && !options.fixes_only;
  table_ = std::make_unique<LiveTable>(out, style);
}

void LiveOutput::emit(const nlohmann::ordered_json& line) {
  if (table_) {
    const std::string type = line.value("type", "");
    if (!options_.fixes_only || type == "fix" || type == "status") table_->add(line);
    return;
  }
  const std::string type = line.value("type", "");
  if (options_.fixes_only && type != "fix") return;
  if (options_.quiet_status && type == "status") return;
  std::fputs(line.dump().c_str(), out_);
  std::fputc('\n', out_);
  std::fflush(out_);  // live use behind a pipe
}

void LiveOutput::error(const std::string& message) {
  const std::string text = tool_ + ": " + message;
  if (table_) {
    table_->note(text);
  } else {
    std::fprintf(stderr, "%s\n", text.c_str());
  }
}

void LiveOutput::finish(const FixSummary& summary) {
  if (table_) table_->finish(summary);
}

}  // namespace dss::tools
