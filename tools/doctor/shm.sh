# Fast DDS files in /dev/shm (DDS-NOTES.md, "Housekeeping"): the one bash definition of which are
# leftovers, sourced by tools/doctor/doctor.sh and tests/system/common.sh. A port segment NAME
# comes with its lock NAME_el (and sem.NAME_mutex); it is a leftover when nobody holds the lock
# (the rule of `fastdds shm clean`). Data-sharing segments (fast_datasharing_*) have no lock.

# fastdds_shm_files [DIR]: the Fast DDS files in DIR (default /dev/shm), names only, sorted.
fastdds_shm_files() {
  ls "${1:-/dev/shm}" 2>/dev/null | grep -E '^(fastrtps_|fast_datasharing_|sem\.fastrtps_)' | sort
}

# fastdds_shm_unheld DIR NAME...: of the port segments NAME in DIR, those whose lock is free.
fastdds_shm_unheld() {
  local dir="$1" f; shift
  for f in "$@"; do
    [[ "$f" == *_el || "$f" == sem.* || "$f" == fast_datasharing_* ]] && continue
    [[ -e "$dir/${f}_el" ]] || continue
    flock -n -x "$dir/${f}_el" true 2>/dev/null && echo "$f"
  done
}

# fastdds_shm_remove DIR NAME: a leftover port segment with its lock and mutex files.
fastdds_shm_remove() {
  rm -f "$1/$2" "$1/${2}_el" "$1/sem.${2}_mutex"
}
