#include "tools/fix_plot.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

extern char** environ;

namespace dss::tools {

namespace {

// Runs argv to its end; its exit status, or -1 when it could not start.
int run_to_end(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int st = 0;
  if (::waitpid(pid, &st, 0) != pid) return -1;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

}  // namespace

std::string plot_fixes_script() { return DSS_PLOT_FIXES_SCRIPT; }

bool FixPlot::check(std::string& error) const {
  if (::access(kPlotPython, X_OK) != 0) {
    error = std::string("--plot needs ") + kPlotPython + " with matplotlib, and there is no " + kPlotPython;
    return false;
  }
  if (::access(plot_fixes_script().c_str(), R_OK) != 0) {
    error = "--plot: the plotting script " + plot_fixes_script() + " is missing";
    return false;
  }
  if (run_to_end({kPlotPython, plot_fixes_script(), "--check"}) != 0) {
    error = std::string("--plot needs matplotlib for ") + kPlotPython +
            " (Debian: apt-get install python3-matplotlib)";
    return false;
  }
  return true;
}

bool FixPlot::write(const std::optional<Truth>& truth, const std::string& title, std::string& error) const {
  char tmpl[] = "/tmp/dss-plot-XXXXXX";
  if (!::mkdtemp(tmpl)) {
    error = "cannot create a temporary directory for the plot";
    return false;
  }
  const std::string dir = tmpl, fixes_path = dir + "/fixes.jsonl", truth_path = dir + "/truth.json";
  std::vector<std::string> cmd = {kPlotPython, plot_fixes_script(), fixes_path, "-o",
                                  png_path_,   "--title",           title};
  {
    std::ofstream f(fixes_path);
    for (const auto& l : fix_lines_) f << l << '\n';
    if (truth) {
      std::ofstream t(truth_path);
      t << truth_to_json(*truth).dump() << '\n';
      cmd.insert(cmd.end(), {"--truth", truth_path});
    }
  }
  const int rc = run_to_end(cmd);
  std::remove(fixes_path.c_str());
  std::remove(truth_path.c_str());
  ::rmdir(dir.c_str());
  if (rc != 0) {
    error =
        "scripts/plot-fixes failed (exit status " + std::to_string(rc) + "); no plot written to " + png_path_;
    return false;
  }
  return true;
}

}  // namespace dss::tools
