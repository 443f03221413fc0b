#pragma once
// `--plot FILE.png`: the fixes of a run, the truth and their 3-sigma ellipses in local north/east
// metres, and the error over time with sigma_geo, drawn by scripts/plot-fixes (matplotlib) from
// the fix lines collected here.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/fix_truth.hpp"

namespace dss::tools {

class FixPlot {
 public:
  explicit FixPlot(std::string png_path) : png_path_(std::move(png_path)) {}
  bool wanted() const { return !png_path_.empty(); }
  // Whether the plot can be drawn (the script is there, python3 imports matplotlib); asked before
  // a run so a long run does not end without its plot. `error` says what is missing.
  bool check(std::string& error) const;
  void add(const nlohmann::ordered_json& fix) { fix_lines_.push_back(fix.dump()); }
  // Writes the PNG titled `title` (the run's summary); `error` says why not.
  bool write(const std::optional<Truth>& truth, const std::string& title, std::string& error) const;
  const std::string& png_path() const { return png_path_; }

 private:
  std::string png_path_;
  std::vector<std::string> fix_lines_;
};

// The plotting script and the interpreter that runs it.
std::string plot_fixes_script();
inline constexpr const char* kPlotPython = "/usr/bin/python3";

}  // namespace dss::tools
