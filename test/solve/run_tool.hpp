#pragma once
// Runs the dss binary (path from the build) and collects its stdout lines.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace dss::test {

struct ToolRun {
  int exit_code = -1;
  std::vector<nlohmann::json> lines;  // stdout, one JSON value per line
  std::string stderr_text;
};

inline ToolRun run_dss(const std::string& args) {
  ToolRun r;
  const auto err_path = std::filesystem::temp_directory_path() /
                        ("dss_stderr_" + std::to_string(::getpid()) + ".txt");
  const std::string cmd = std::string(DSS_BINARY) + " " + args + " 2>" + err_path.string();
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  std::string cur;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) {
    cur += buf;
    if (!cur.empty() && cur.back() == '\n') {
      r.lines.push_back(nlohmann::json::parse(cur));
      cur.clear();
    }
  }
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(err_path);
  std::string l;
  while (std::getline(e, l)) r.stderr_text += l + "\n";
  std::filesystem::remove(err_path);
  return r;
}

// A scratch directory removed at the end of the test.
struct ScratchDir {
  std::filesystem::path path;
  explicit ScratchDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() /
             (name + "_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() { std::filesystem::remove_all(path); }
  std::string write(const std::string& file, const std::string& text) const {
    const auto p = path / file;
    std::ofstream(p) << text;
    return p.string();
  }
};

}  // namespace dss::test
