# Shared by the system tests: Fast DDS /dev/shm bookkeeping and small helpers.
# A test snapshots the Fast DDS files before it starts anything; at the end it removes the
# zombies (segments whose "<name>_el" lock nobody holds, the rule of `fastdds shm clean`) that
# appeared since, and fails if there were any: the processes it started must shut down cleanly.

# shellcheck source=../../tools/doctor/shm.sh
source "$(dirname "${BASH_SOURCE[0]}")/../../tools/doctor/shm.sh"
shm_snapshot() { fastdds_shm_files /dev/shm; }

SHM_BEFORE="$(shm_snapshot)"

# Segments new since the snapshot whose lock nobody holds.
shm_zombies() {
  # shellcheck disable=SC2046
  fastdds_shm_unheld /dev/shm $(comm -13 <(echo "$SHM_BEFORE") <(shm_snapshot))
}

shm_check() {
  # A segment of a process starting or stopping right now (another test's) may look free for a
  # moment: only what is still a zombie half a second later counts.
  local first f zombies=0
  first="$(shm_zombies)"
  [[ -z "$first" ]] && return 0
  sleep 0.5
  for f in $(comm -12 <(echo "$first" | sort) <(shm_zombies | sort)); do
    echo "leftover in /dev/shm: $f (removed)" >&2
    fastdds_shm_remove /dev/shm "$f"
    zombies=$((zombies + 1))
  done
  return $zombies
}

fail() { echo "FAIL: $*" >&2; shm_check || true; exit 1; }

# own_dev_shm "$@" (first thing in a test that SIGKILLs Fast DDS processes): runs the script again
# in a mount namespace of its own with a private, empty /dev/shm, so that the segments its killed
# processes leave cannot reach the checks of the tests running beside it (and it checks its own).
# Needs root: else exit 77 (ctest: skipped, with the reason).
own_dev_shm() {
  [[ -n "${WMR_OWN_DEV_SHM:-}" ]] && return 0
  [[ "$(id -u)" == 0 ]] || { echo "SKIP: a /dev/shm of its own needs root"; exit 77; }
  unshare -m true 2>/dev/null || { echo "SKIP: no mount namespace here (unshare -m)"; exit 77; }
  WMR_OWN_DEV_SHM=1 exec unshare -m bash -c \
    'mount -t tmpfs -o size=512m,mode=1777 wmrshm /dev/shm || exit 77; exec bash "$0" "$@"' \
    "$0" "$@"
}

# Network namespaces (the multi-host tests): exit 77 (ctest: skipped, shown as such) when this
# machine cannot make them — not root, or no permission for `ip netns add` — with the reason.
require_netns() {
  [[ "$(id -u)" == 0 ]] || { echo "SKIP: network namespaces need root"; exit 77; }
  local probe="wmrprobe$$"
  if ! ip netns add "$probe" 2>/dev/null; then
    echo "SKIP: ip netns add is not permitted here"
    exit 77
  fi
  ip netns del "$probe"
}
