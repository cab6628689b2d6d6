#!/usr/bin/env bash
# wmr doctor (ctest system.doctor): in a private folder under /dev/shm (--shm-dir), a crafted
# Fast DDS leftover nobody holds is reported and `--fix` removes it — with its _el and sem. files —
# and nothing else: not a segment whose lock a process holds, not a file that is not Fast DDS's.
# A domain with a wmr-robot on it is reported in use, by name; a free one is not. A broken
# loopback profile is a FAIL naming the file's problem, exit 1.
#   doctor.sh BIN_DIR FREE_DOMAIN USED_DOMAIN
set -uo pipefail
source "$(dirname "$0")/common.sh"
BIN="$1" FREE="$2" USED="$3"
DOCTOR="$(dirname "$0")/../../tools/doctor/doctor.sh"
WORK="$(mktemp -d /tmp/wmr-doctor-XXXXXX)"
SHM="$(mktemp -d /dev/shm/wmr-doctor-test-XXXXXX)"
source "$(dirname "$0")/processes.sh" || exit 1
trap 'cleanup; rm -rf "$SHM"' EXIT

free=fastrtps_wmrdoctor_free_$$ held=fastrtps_wmrdoctor_held_$$
touch "$SHM/$free" "$SHM/${free}_el" "$SHM/sem.${free}_mutex"
touch "$SHM/$held" "$SHM/${held}_el" "$SHM/unrelated_$$"
orphan=fastrtps_wmrdoctor_orphan_$$ lockless=fastrtps_wmrdoctor_lockless_$$
touch "$SHM/${orphan}_el" "$SHM/$lockless"  # a free lock without its segment; a segment without its lock
start holder bash -c 'exec 9>>"$1"; flock -x 9; exec sleep 120' _ "$SHM/${held}_el"
for _ in $(seq 50); do flock -n -x "$SHM/${held}_el" true 2>/dev/null || break; sleep 0.1; done

bash "$DOCTOR" --domain "$FREE" --shm-dir "$SHM" > "$WORK/1.out" 2>&1; rc=$?
cat "$WORK/1.out"
grep -qE "^warn +shm .*1 Fast DDS leftover\(s\) .*: $free\$" "$WORK/1.out" || die "the leftover was not reported"
grep -q "$held" "$WORK/1.out" && die "the held segment was reported"
grep -qE "^warn +shm +1 free lock file\(s\) whose segment is gone: ${orphan}_el\$" "$WORK/1.out" || die "the orphan lock was not reported"
grep -qE "^warn +shm +1 Fast DDS segment\(s\) without their _el lock.*: $lockless;" "$WORK/1.out" || die "the lockless segment was not reported"
grep -qE "^ok +domain +domain $FREE: no other participant" "$WORK/1.out" || die "domain $FREE not reported free"
grep -qE "^ok +profile +fastdds" "$WORK/1.out" && grep -qE "^ok +profile +cyclonedds" "$WORK/1.out" ||
  die "the loopback profiles were not found to load"
if grep -q "^FAIL" "$WORK/1.out"; then [[ $rc -eq 1 ]] || die "a FAIL with exit $rc"; else [[ $rc -eq 0 ]] || die "exit $rc without a FAIL"; fi

bash "$DOCTOR" --domain "$FREE" --shm-dir "$SHM" --fix > "$WORK/2.out" 2>&1
grep -qE "^ok +shm +removed 1 Fast DDS leftover\(s\) nobody held: $free\$" "$WORK/2.out" ||
  { cat "$WORK/2.out"; die "--fix did not say it removed the leftover"; }
for f in "$free" "${free}_el" "sem.${free}_mutex"; do [[ -e "$SHM/$f" ]] && die "--fix left $f"; done
for f in "$held" "${held}_el" "unrelated_$$" "$lockless"; do [[ -e "$SHM/$f" ]] || die "--fix removed $f"; done
[[ -e "$SHM/${orphan}_el" ]] && die "--fix left the orphan lock ${orphan}_el"
bash "$DOCTOR" --domain "$FREE" --shm-dir "$SHM" > "$WORK/3.out" 2>&1
grep -qE "^ok +shm +no Fast DDS segment in .* whose lock is free" "$WORK/3.out" || { cat "$WORK/3.out"; die "still a leftover after --fix"; }
grep -q "free lock file" "$WORK/3.out" && { cat "$WORK/3.out"; die "the orphan lock is still there after --fix"; }

# A domain in use.
start robot "$BIN/wmr-robot" --mode realtime --domain "$USED" --log-level warn
sleep 1
bash "$DOCTOR" --domain "$USED" --shm-dir "$SHM" > "$WORK/4.out" 2>&1
grep -qE "^warn +domain +domain $USED is in use by: .*wmr-robot" "$WORK/4.out" ||
  { cat "$WORK/4.out"; die "domain $USED not reported in use by wmr-robot"; }
kill -TERM "$(pid robot)"; wait "$(pid robot)" || die "wmr-robot exited with $? after SIGTERM"

# A broken loopback profile: FAIL, exit 1, the file named.
cp -r "$(dirname "$0")/../../deploy" "$WORK/deploy"
echo "<dds><profiles>" > "$WORK/deploy/dds/fastdds_loopback.xml"
WMR_DEPLOY_DIR="$WORK/deploy" bash "$DOCTOR" --domain "$FREE" --shm-dir "$SHM" > "$WORK/5.out" 2>&1; rc=$?
[[ $rc -eq 1 ]] || { cat "$WORK/5.out"; die "a broken profile gave exit $rc, expected 1"; }
grep -qE "^FAIL +profile +fastdds: .*fastdds_loopback.xml" "$WORK/5.out" ||
  { cat "$WORK/5.out"; die "the broken profile was not named"; }
grep -qE "^ok +profile +cyclonedds" "$WORK/5.out" || die "cyclonedds reported broken too"

bash "$DOCTOR" --domain 999 > /dev/null 2> "$WORK/6.err"; rc=$?
[[ $rc -eq 2 ]] && grep -q -- "--domain '999': expected 0..232" "$WORK/6.err" || die "--domain 999: exit $rc"
shm_check || fail "Fast DDS files left in /dev/shm"
echo OK
