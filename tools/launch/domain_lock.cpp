#include "launch/domain_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace wmr::launch {

namespace fs = std::filesystem;

namespace {

struct Held {
  std::string path;
  int fd;
};

std::mutex g_mutex;
std::vector<Held> g_held;  // guarded by g_mutex

void check_private(const fs::path& dir) {
  struct stat st {};
  if (::lstat(dir.c_str(), &st) != 0) {
    throw std::runtime_error("domain lock directory " + dir.string() + ": " + std::strerror(errno));
  }
  if (!S_ISDIR(st.st_mode) || st.st_uid != ::getuid() || (st.st_mode & 077) != 0) {
    throw std::runtime_error("domain lock directory " + dir.string() +
                             " is not a private directory of this user (expected a directory "
                             "owned by uid " +
                             std::to_string(::getuid()) +
                             " with mode 0700); remove it or set "
                             "XDG_RUNTIME_DIR");
  }
}

}  // namespace

fs::path domain_lock_dir() {
  fs::path dir;
  if (const char* xdg = std::getenv("XDG_RUNTIME_DIR"); xdg != nullptr && *xdg == '/') {
    dir = fs::path(xdg) / "wmr";
  } else {
    dir = fs::temp_directory_path() / ("wmr-" + std::to_string(::getuid()));
  }
  if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST) {
    throw std::runtime_error("domain lock directory " + dir.string() + ": " + std::strerror(errno));
  }
  check_private(dir);
  return dir;
}

bool try_lock_domain(unsigned d) {
  static const bool registered = [] { return std::atexit([] { release_domain_locks(); }) == 0; }();
  (void)registered;
  const std::string path = (domain_lock_dir() / ("domain-" + std::to_string(d) + ".lock")).string();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0600);
  if (fd < 0) return false;
  struct stat held {};
  struct stat named {};
  // Locked, a regular file of ours, and still the file the path names: a holder removes the file
  // at exit before it unlocks, so a lock won on a removed file is no lock.
  const bool ok = ::flock(fd, LOCK_EX | LOCK_NB) == 0 && ::fstat(fd, &held) == 0 &&
                  S_ISREG(held.st_mode) && held.st_uid == ::getuid() &&
                  ::lstat(path.c_str(), &named) == 0 && named.st_ino == held.st_ino &&
                  named.st_dev == held.st_dev;
  if (!ok) {
    ::close(fd);
    return false;
  }
  const std::lock_guard<std::mutex> lock(g_mutex);
  g_held.push_back({path, fd});
  return true;
}

void release_domain_locks() noexcept {
  const std::lock_guard<std::mutex> lock(g_mutex);
  for (const Held& h : g_held) {
    ::unlink(h.path.c_str());  // first: see try_lock_domain
    ::close(h.fd);
  }
  g_held.clear();
}

}  // namespace wmr::launch
