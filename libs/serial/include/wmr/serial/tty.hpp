#pragma once
/// @file POSIX serial lines for the wheel boards' protocol (docs/PROTOCOL.md): a tty opened raw,
/// 8N1, non-blocking, at a standard baud rate; and pseudo-terminal pairs (openpty) on which
/// `wmr-board` plays the boards. Errors name the device and say what to do.

#include <string>
#include <vector>

namespace wmr::serial {

/// The standard rates this build accepts (50 … 4000000 bit/s).
const std::vector<int>& standard_bauds();

/// The termios constant of `baud`. @throws std::invalid_argument naming the value and listing
/// the standard rates.
unsigned baud_constant(int baud);

/// Bits on the wire per byte in 8N1: start + 8 data + stop.
inline constexpr int kBitsPerByte = 10;
/// Time one byte takes on the wire at `baud`, s (2.083 ms at 4800 bit/s).
inline double byte_time_s(int baud) {
  return static_cast<double>(kBitsPerByte) / static_cast<double>(baud);
}

/// Sets an open tty to raw mode, 8N1, no flow control, the receiver on, modem lines ignored,
/// `baud` both ways; reads return at once (VMIN = VTIME = 0). `what` names the device in errors.
/// @throws std::system_error naming `what`.
void configure_raw(int fd, int baud, const std::string& what);

/// Opens `path` read-write, non-blocking, not as the controlling terminal, and configures it
/// raw at `baud`. @throws std::system_error whose message names `path` and, for a missing device
/// or a permission problem, what to do.
int open_tty(const std::string& path, int baud);

/// A pseudo-terminal pair: the master (the board's end), non-blocking and raw, and the path of
/// its slave (the driver's end, e.g. /dev/pts/3). The slave is opened once and kept open
/// (`slave_fd`) so that the master does not see a hang-up before the driver first opens it;
/// close it when the driver has opened its own.
struct Pty {
  int master_fd = -1;
  int slave_fd = -1;
  std::string slave_path;
};
/// @throws std::system_error.
Pty open_pty(int baud);

/// Points `link` at `target` atomically (a new symlink renamed over the old one).
/// @throws std::system_error naming `link`.
void replace_symlink(const std::string& target, const std::string& link);

}  // namespace wmr::serial
