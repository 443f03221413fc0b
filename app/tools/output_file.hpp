#pragma once
// The files of one tool run (docs/host-inputs.md): inputs opened with a clear refusal (a
// directory is not an empty log), outputs written to a temporary beside the target and renamed
// over it only when every write succeeded, an output that would overwrite an input of the same
// run refused, and stdout checked before exit. Every failure names the path and strerror.
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace dss::tools {

// The exit codes of every subcommand (docs/host-inputs.md, `dss --help`).
inline constexpr int kExitOk = 0;        // success: every input accepted, a result written
inline constexpr int kExitRejected = 1;  // some input rejected, no result, or a write failed
inline constexpr int kExitUsage = 2;     // the command line itself is wrong

// Opens `path` for reading; false with "cannot open PATH: <strerror>" or "PATH is a directory".
bool open_input_file(const std::string& path, std::ifstream& in, std::string& error);

// Same path (after resolving links and "..") as another file, existing or not.
bool same_file(const std::string& a, const std::string& b);

// Empty when no output names one of the inputs (or another output), else the refusal.
std::string output_overlap_error(const std::vector<std::string>& inputs,
                                 const std::vector<std::string>& outputs);

// A file written through a temporary in the same folder: commit() flushes, closes and renames
// it over `path`; destroyed without commit() it is removed and `path` is left as it was.
class OutputFile {
 public:
  explicit OutputFile(std::string path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  std::FILE* file() { return f_; }

  bool write(const std::string& text);
  bool commit();

 private:
  bool fail(const char* what);
  std::string path_, tmp_;
  std::FILE* f_ = nullptr;
  std::string error_;
};

// Flushes stdout and reports a failed write ("dss solve: writing stdout: No space left on
// device"); returns `code` when stdout is fine, kExitRejected when not.
int finish_stdout(const char* tool, int code);

}  // namespace dss::tools
