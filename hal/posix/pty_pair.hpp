#pragma once
// A pseudo-terminal pair for tests and emulators: the master end is held here as a SerialPort
// (what an emulated sensor writes is what a driver reads on the slave path, and back). Both ends
// are raw (no echo, no line editing, no CR/LF mapping). The pair keeps its own slave fd open so
// that the master does not see a hang-up while no driver has the slave open.
#include <string>

#include "hal/posix/fd_port.hpp"

namespace dss::hal::posix {

class PtyMaster final : public FdPort {
 public:
  // Creates the pair. kError (errno in last_errno()) on failure.
  IoStatus open();
  // The slave's path (/dev/pts/N) for the driver side to open.
  const std::string& slave_path() const { return slave_path_; }
  // The master ignores line settings (a pty has no baud); accepted for the concept.
  IoStatus configure(const LineSettings&) { return is_open() ? IoStatus::kOk : IoStatus::kDisconnected; }
  using FdPort::discard_input;
  using FdPort::read;
  using FdPort::write;
  // Closes both ends: a driver on the slave sees a hang-up (kDisconnected).
  void hang_up();
  ~PtyMaster();

 private:
  std::string slave_path_;
  int slave_keepalive_fd_ = -1;
};
static_assert(SerialPort<PtyMaster>);

}  // namespace dss::hal::posix
