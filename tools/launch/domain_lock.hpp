#pragma once
/// @file The lock files that keep concurrent runs off each other's DDS domain. They live in a
/// private directory of the user — `$XDG_RUNTIME_DIR/wmr` when that is set, else
/// `<temp dir>/wmr-<uid>` — made with mode 0700 and refused unless it is a real directory owned
/// by the user with no group or other access (another user cannot plant, block or read them).
/// Each file is `domain-<d>.lock`, opened with O_NOFOLLOW and mode 0600, held with flock(2) for
/// the rest of the process and removed at its normal exit.

#include <filesystem>
#include <optional>

namespace wmr::launch {

/// The private directory of the lock files, made if missing.
/// @throws std::runtime_error naming it when it cannot be made or is not private.
std::filesystem::path domain_lock_dir();

/// Takes the lock of domain `d` without waiting: true when this process now holds it (until exit;
/// the file is removed at exit), false when another process holds it or the path is not a
/// regular file of ours (a symlink is never followed).
bool try_lock_domain(unsigned d);

/// Releases every lock this process holds and removes its files (also run at exit).
void release_domain_locks() noexcept;

}  // namespace wmr::launch
