// The domain lock files of pick_free_domain (tools/launch/domain_lock.hpp): in a private
// directory of the user, never through a symlink, mode 0600, removed at exit.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "launch/domain_lock.hpp"
#include "launch/launcher.hpp"

namespace wmr::launch {
namespace {

namespace fs = std::filesystem;

class DomainLock : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "wmr-lock-test-XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    runtime_ = tmpl;
    ::setenv("XDG_RUNTIME_DIR", runtime_.c_str(), 1);
  }
  void TearDown() override {
    release_domain_locks();
    ::unsetenv("XDG_RUNTIME_DIR");
    fs::permissions(runtime_, fs::perms::owner_all);
    fs::remove_all(runtime_);
  }
  static unsigned mode_of(const fs::path& p) {
    struct stat st {};
    EXPECT_EQ(::lstat(p.c_str(), &st), 0) << p;
    return st.st_mode & 07777;
  }
  fs::path runtime_;
};

TEST_F(DomainLock, FilesArePrivateAndRemovedOnRelease) {
  const unsigned d = pick_free_domain(190, 199);
  const fs::path dir = runtime_ / "wmr";
  EXPECT_EQ(domain_lock_dir(), dir);
  EXPECT_EQ(mode_of(dir), 0700u);
  const fs::path file = dir / ("domain-" + std::to_string(d) + ".lock");
  ASSERT_TRUE(fs::exists(file));
  EXPECT_EQ(mode_of(file), 0600u);
  // Held: the same domain is not handed out twice.
  EXPECT_FALSE(try_lock_domain(d));
  EXPECT_NE(pick_free_domain(d, 199), d);
  release_domain_locks();
  EXPECT_FALSE(fs::exists(file)) << "the lock file outlives its holder";
  EXPECT_TRUE(try_lock_domain(d)) << "free again after release";
}

TEST_F(DomainLock, RemovedAtExit) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const unsigned d = pick_free_domain(190, 199);
    std::ofstream(runtime_ / "picked") << d;
    // Held while the process runs (else this test would pass for a lock file made elsewhere).
    const bool held = fs::exists(runtime_ / "wmr" / ("domain-" + std::to_string(d) + ".lock"));
    std::exit(held ? 0 : 3);  // atexit handlers run
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  unsigned d = 0;
  std::ifstream(runtime_ / "picked") >> d;
  ASSERT_GE(d, 190u);
  EXPECT_FALSE(fs::exists(runtime_ / "wmr" / ("domain-" + std::to_string(d) + ".lock")));
}

TEST_F(DomainLock, ASymlinkIsNeverFollowed) {
  const fs::path dir = domain_lock_dir();
  const fs::path victim = runtime_ / "victim";
  fs::create_symlink(victim, dir / "domain-190.lock");
  EXPECT_FALSE(try_lock_domain(190));
  EXPECT_FALSE(fs::exists(victim)) << "open followed the symlink and created its target";
  EXPECT_NE(pick_free_domain(190, 199), 190u);
}

TEST_F(DomainLock, ADirectoryOthersCanWriteIsRefused) {
  const fs::path dir = domain_lock_dir();
  fs::permissions(dir, fs::perms::owner_all | fs::perms::group_all | fs::perms::others_all);
  try {
    (void)pick_free_domain(190, 199);
    FAIL() << "accepted a world-writable lock directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a private directory"), std::string::npos) << e.what();
  }
  // A symlink in its place (to a directory someone else controls) is refused too.
  fs::remove_all(dir);
  fs::create_directory(runtime_ / "elsewhere");
  fs::permissions(runtime_ / "elsewhere", fs::perms::owner_all);
  fs::create_directory_symlink(runtime_ / "elsewhere", dir);
  EXPECT_THROW((void)domain_lock_dir(), std::runtime_error);
}

}  // namespace
}  // namespace wmr::launch
