// termios and pty helpers (tty.hpp): baud table, raw pty pairs, opening errors, symlinks.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "temp_dir.hpp"
#include "wmr/serial/tty.hpp"

namespace wmr::serial {
namespace {

using Bytes = std::vector<std::uint8_t>;

/// Reads `n` bytes from non-blocking `fd`, waiting with poll() (bounded).
Bytes read_exactly(int fd, std::size_t n) {
  Bytes out;
  std::array<std::uint8_t, 512> buf{};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (out.size() < n && std::chrono::steady_clock::now() < deadline) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    const ssize_t got = ::read(fd, buf.data(), std::min(buf.size(), n - out.size()));
    if (got > 0) out.insert(out.end(), buf.begin(), buf.begin() + got);
  }
  return out;
}

void write_all(int fd, const Bytes& b) {
  ASSERT_EQ(::write(fd, b.data(), b.size()), static_cast<ssize_t>(b.size()));
}

struct PtyGuard {
  Pty p;
  ~PtyGuard() {
    if (p.master_fd >= 0) ::close(p.master_fd);
    if (p.slave_fd >= 0) ::close(p.slave_fd);
  }
};

using test::TempDir;

TEST(Baud, KnownRatesGiveTheirTermiosConstant) {
  EXPECT_EQ(baud_constant(4800), static_cast<unsigned>(B4800));
  EXPECT_EQ(baud_constant(9600), static_cast<unsigned>(B9600));
  EXPECT_EQ(baud_constant(115200), static_cast<unsigned>(B115200));
  const auto& bauds = standard_bauds();
  EXPECT_TRUE(std::is_sorted(bauds.begin(), bauds.end()));
  EXPECT_EQ(bauds.front(), 50);
  EXPECT_EQ(bauds.back(), 4000000);
  for (const int b : bauds) EXPECT_NO_THROW((void)baud_constant(b)) << b;
}

TEST(Baud, UnknownRateNamesItAndListsTheStandardOnes) {
  for (const int bad : {4801, 0, -4800, 14400}) {
    try {
      (void)baud_constant(bad);
      FAIL() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(std::to_string(bad)), std::string::npos) << what;
      EXPECT_NE(what.find("4800"), std::string::npos) << what;
      EXPECT_NE(what.find("115200"), std::string::npos) << what;
    }
  }
}

TEST(Baud, ByteTimeIsTenBits) {
  EXPECT_NEAR(byte_time_s(4800), 2.0833e-3, 1e-7);
  EXPECT_DOUBLE_EQ(byte_time_s(9600), 10.0 / 9600.0);
  EXPECT_EQ(kBitsPerByte, 10);
}

TEST(Pty, PairCarriesEveryByteValueBothWaysUnchanged) {
  PtyGuard g{open_pty(4800)};
  ASSERT_GE(g.p.master_fd, 0);
  ASSERT_GE(g.p.slave_fd, 0);
  EXPECT_EQ(g.p.slave_path.rfind("/dev/pts/", 0), 0U) << g.p.slave_path;
  ASSERT_NE(::fcntl(g.p.master_fd, F_GETFL) & O_NONBLOCK, 0);  // or the reads below block

  // Raw: no echo, no CR/LF translation, no flow-control or signal characters.
  Bytes all(256);
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<std::uint8_t>(i);
  write_all(g.p.master_fd, all);
  EXPECT_EQ(read_exactly(g.p.slave_fd, all.size()), all);
  write_all(g.p.slave_fd, all);
  EXPECT_EQ(read_exactly(g.p.master_fd, all.size()), all);
  std::array<std::uint8_t, 16> extra{};
  EXPECT_LE(::read(g.p.master_fd, extra.data(), extra.size()), 0);  // no echo came back

  termios t{};
  ASSERT_EQ(::tcgetattr(g.p.slave_fd, &t), 0);
  EXPECT_EQ(::cfgetospeed(&t), static_cast<speed_t>(B4800));
  EXPECT_EQ(t.c_lflag & (ICANON | ECHO | ISIG), 0U);
  EXPECT_EQ(t.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(t.c_cc[VMIN], 0);
}

TEST(OpenTty, OpensAPtySlaveNonBlockingAndRaw) {
  PtyGuard g{open_pty(9600)};
  const int fd = open_tty(g.p.slave_path, 4800);
  ASSERT_GE(fd, 0);
  ASSERT_NE(::fcntl(fd, F_GETFL) & O_NONBLOCK, 0);
  EXPECT_NE(::fcntl(fd, F_GETFD) & FD_CLOEXEC, 0);
  std::array<std::uint8_t, 8> buf{};
  const ssize_t n = ::read(fd, buf.data(), buf.size());  // nothing there: returns at once
  EXPECT_LE(n, 0);
  termios t{};
  ASSERT_EQ(::tcgetattr(fd, &t), 0);
  EXPECT_EQ(::cfgetispeed(&t), static_cast<speed_t>(B4800));
  write_all(g.p.master_fd, {0x0D, 0x0A, 0xA5});
  EXPECT_EQ(read_exactly(fd, 3), (Bytes{0x0D, 0x0A, 0xA5}));
  ::close(fd);
}

TEST(OpenTty, MissingDeviceNamesThePathAndWhatToCheck) {
  TempDir dir;
  const std::string path = dir.file("ttyUSB9");
  try {
    (void)open_tty(path, 4800);
    FAIL() << "opened";
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code().value(), ENOENT);
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("plugged in"), std::string::npos) << what;
  }
}

TEST(OpenTty, NotATerminalIsRefusedNamingIt) {
  TempDir dir;
  const std::string path = dir.file("plain");
  const int fd = ::open(path.c_str(), O_CREAT | O_WRONLY, 0600);
  ASSERT_GE(fd, 0);
  ::close(fd);
  try {
    (void)open_tty(path, 4800);
    FAIL() << "opened";
  } catch (const std::system_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("not a terminal"), std::string::npos) << what;
  }
}

TEST(OpenTty, BadBaudIsRefusedBeforeTheDevice) {
  EXPECT_THROW((void)open_tty("/nonexistent/tty", 4801), std::invalid_argument);
}

TEST(Symlink, ReplaceSymlinkCreatesAndRepointsIt) {
  TempDir dir;
  const std::string link = dir.file("wheels");
  replace_symlink("/dev/pts/1", link);
  EXPECT_EQ(std::filesystem::read_symlink(link).string(), "/dev/pts/1");
  replace_symlink(dir.file("other"), link);
  EXPECT_EQ(std::filesystem::read_symlink(link).string(), dir.file("other"));
  // No temporary left behind.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.file(""))) {
    ++entries;
  }
  EXPECT_EQ(entries, 1);
}

TEST(Symlink, FailureNamesTheLink) {
  const std::string link = "/nonexistent-dir-wmr/wheels";
  try {
    replace_symlink("/dev/null", link);
    FAIL() << "created";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir-wmr/wheels"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace wmr::serial
