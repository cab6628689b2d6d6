#include "wmr/serial/tty.hpp"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace wmr::serial {

namespace {

const std::vector<std::pair<int, speed_t>>& table() {
  static const std::vector<std::pair<int, speed_t>> t{
      {50, B50},           {75, B75},           {110, B110},         {134, B134},
      {150, B150},         {200, B200},         {300, B300},         {600, B600},
      {1200, B1200},       {1800, B1800},       {2400, B2400},       {4800, B4800},
      {9600, B9600},       {19200, B19200},     {38400, B38400},     {57600, B57600},
      {115200, B115200},   {230400, B230400},   {460800, B460800},   {500000, B500000},
      {576000, B576000},   {921600, B921600},   {1000000, B1000000}, {1152000, B1152000},
      {1500000, B1500000}, {2000000, B2000000}, {2500000, B2500000}, {3000000, B3000000},
      {3500000, B3500000}, {4000000, B4000000}};
  return t;
}

[[noreturn]] void fail(int err, const std::string& what) {
  throw std::system_error(err, std::generic_category(), what);
}

}  // namespace

const std::vector<int>& standard_bauds() {
  static const std::vector<int> v = [] {
    std::vector<int> r;
    for (const auto& [b, c] : table()) r.push_back(b);
    return r;
  }();
  return v;
}

unsigned baud_constant(int baud) {
  for (const auto& [b, c] : table()) {
    if (b == baud) return static_cast<unsigned>(c);
  }
  std::string list;
  for (const int b : standard_bauds()) list += (list.empty() ? "" : ", ") + std::to_string(b);
  throw std::invalid_argument("baud " + std::to_string(baud) + ": expected a standard rate (" +
                              list + ")");
}

void configure_raw(int fd, int baud, const std::string& what) {
  const auto speed = static_cast<speed_t>(baud_constant(baud));
  termios t{};
  if (tcgetattr(fd, &t) != 0) fail(errno, what + ": not a terminal (tcgetattr)");
  cfmakeraw(&t);
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (cfsetispeed(&t, speed) != 0 || cfsetospeed(&t, speed) != 0) {
    fail(errno, what + ": cannot set " + std::to_string(baud) + " bit/s");
  }
  if (tcsetattr(fd, TCSANOW, &t) != 0) fail(errno, what + ": tcsetattr");
}

int open_tty(const std::string& path, int baud) {
  (void)baud_constant(baud);  // a bad rate is the caller's error, before the device is touched
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    std::string hint;
    if (err == ENOENT) hint = " (is the device plugged in, and is the path right?)";
    if (err == EACCES) {
      hint = " (add the user to the 'dialout' group or install a udev rule: docs/RUNNING.md)";
    }
    if (err == EBUSY) hint = " (another program has it open)";
    fail(err, "device " + path + hint);
  }
  try {
    configure_raw(fd, baud, "device " + path);
  } catch (...) {
    ::close(fd);
    throw;
  }
  return fd;
}

Pty open_pty(int baud) {
  int master = -1;
  int slave = -1;
  char name[256] = {};
  if (::openpty(&master, &slave, name, nullptr, nullptr) != 0) fail(errno, "openpty");
  Pty p;
  p.master_fd = master;
  p.slave_fd = slave;
  p.slave_path = name;
  try {
    configure_raw(master, baud, "pty master of " + p.slave_path);
    configure_raw(slave, baud, "pty " + p.slave_path);
    const int flags = ::fcntl(master, F_GETFL);
    if (flags < 0 || ::fcntl(master, F_SETFL, flags | O_NONBLOCK) != 0) {
      fail(errno, "pty master of " + p.slave_path + ": O_NONBLOCK");
    }
    (void)::fcntl(master, F_SETFD, FD_CLOEXEC);
    (void)::fcntl(slave, F_SETFD, FD_CLOEXEC);
  } catch (...) {
    ::close(master);
    ::close(slave);
    throw;
  }
  return p;
}

void replace_symlink(const std::string& target, const std::string& link) {
  const std::string tmp = link + ".tmp" + std::to_string(::getpid());
  (void)::unlink(tmp.c_str());
  if (::symlink(target.c_str(), tmp.c_str()) != 0) fail(errno, "symlink " + tmp);
  if (std::rename(tmp.c_str(), link.c_str()) != 0) {
    const int err = errno;
    (void)::unlink(tmp.c_str());
    fail(err, "link " + link);
  }
}

}  // namespace wmr::serial
