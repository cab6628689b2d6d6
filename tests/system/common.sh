# Shared by the system tests: Fast DDS /dev/shm bookkeeping and small helpers.
# A test snapshots the Fast DDS files before it starts anything; at the end it removes the
# zombies (segments whose "<name>_el" lock nobody holds, the rule of `fastdds shm clean`) that
# appeared since, and fails if there were any: the processes it started must shut down cleanly.

shm_snapshot() { ls /dev/shm 2>/dev/null | grep -E '^(fastrtps_|fast_datasharing_|sem\.fastrtps_)' | sort; }

SHM_BEFORE="$(shm_snapshot)"

# Segments new since the snapshot whose lock nobody holds.
shm_zombies() {
  local f
  for f in $(comm -13 <(echo "$SHM_BEFORE") <(shm_snapshot)); do
    [[ "$f" == *_el || "$f" == sem.* ]] && continue
    [[ -e "/dev/shm/${f}_el" ]] || continue
    flock -n -x "/dev/shm/${f}_el" true 2>/dev/null && echo "$f"
  done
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
    rm -f "/dev/shm/$f" "/dev/shm/${f}_el" "/dev/shm/sem.${f}_mutex"
    zombies=$((zombies + 1))
  done
  return $zombies
}

fail() { echo "FAIL: $*" >&2; shm_check || true; exit 1; }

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
