#include "tools/output_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace dss::tools {

namespace fs = std::filesystem;

bool open_input_file(const std::string& path, std::ifstream& in, std::string& error) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    error = path + " is a directory, not a file";
    return false;
  }
  errno = 0;
  in.open(path, std::ios::binary);
  if (!in) {
    error = "cannot open " + path + ": " + std::strerror(errno ? errno : ENOENT);
    return false;
  }
  return true;
}

bool same_file(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty() || a == "-" || b == "-") return false;
  std::error_code ea, eb;
  if (fs::exists(a, ea) && fs::exists(b, eb)) return fs::equivalent(a, b, ea);
  return fs::weakly_canonical(a, ea) == fs::weakly_canonical(b, eb);
}

std::string output_overlap_error(const std::vector<std::string>& inputs,
                                 const std::vector<std::string>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    for (const std::string& in : inputs)
      if (same_file(outputs[i], in))
        return "output " + outputs[i] + " is also an input of this run (" + in +
               "): refusing to overwrite it";
    for (std::size_t k = 0; k < i; ++k)
      if (same_file(outputs[i], outputs[k]))
        return "outputs " + outputs[k] + " and " + outputs[i] + " are the same file";
  }
  return "";
}

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  // A device or pipe (/dev/stdout, /dev/full, a FIFO) is written as it is: never replaced.
  std::error_code ec;
  const auto st = fs::status(path_, ec);
  const bool special = fs::exists(st) && !fs::is_regular_file(st);
  if (!special) tmp_ = path_ + ".tmp." + std::to_string(::getpid());
  errno = 0;
  f_ = std::fopen(special ? path_.c_str() : tmp_.c_str(), "wb");
  if (!f_) {
    error_ = "cannot write " + path_ + ": " + std::strerror(errno);
    tmp_.clear();
  }
}

OutputFile::~OutputFile() {
  if (f_) std::fclose(f_);
  if (!tmp_.empty()) std::remove(tmp_.c_str());
}

bool OutputFile::fail(const char* what) {
  if (error_.empty()) error_ = std::string(what) + " " + path_ + ": " + std::strerror(errno);
  return false;
}

bool OutputFile::write(const std::string& text) {
  if (!f_) return false;
  errno = 0;
  if (std::fwrite(text.data(), 1, text.size(), f_) != text.size()) return fail("writing");
  return true;
}

bool OutputFile::commit() {
  if (!f_) return false;
  errno = 0;
  if (std::fflush(f_) != 0 || std::ferror(f_)) return fail("writing");
  if (!tmp_.empty() && ::fsync(::fileno(f_)) != 0) return fail("writing");
  const int closed = std::fclose(f_);
  f_ = nullptr;
  if (closed != 0) return fail("writing");
  if (tmp_.empty()) return true;
  std::error_code ec;
  fs::rename(tmp_, path_, ec);
  if (ec) {
    error_ = "cannot write " + path_ + ": " + ec.message();
    return false;
  }
  tmp_.clear();
  return true;
}

int finish_stdout(const char* tool, int code) {
  errno = 0;
  if (std::fflush(stdout) == 0 && !std::ferror(stdout)) return code;
  int err = errno;
  if (err == 0) {
    // The failure happened inside an earlier printf and its errno is gone: one more byte
    // (the output is lost already) says why.
    std::clearerr(stdout);
    std::fputc('\n', stdout);
    err = std::fflush(stdout) != 0 ? errno : 0;
  }
  std::fprintf(stderr, "%s: writing stdout: %s\n", tool, std::strerror(err ? err : EIO));
  return kExitRejected;
}

}  // namespace dss::tools
