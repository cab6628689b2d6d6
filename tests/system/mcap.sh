#!/usr/bin/env bash
# MCAP export checked by readers no one in wmr wrote (ctest system.mcap; docs/TELEMETRY.md):
# a lockstep run of TASK recorded on the six processes, exported with `wmr-recording export --mcap`,
# then tools/js/check_mcap.mjs (npm's @mcap/core + @foxglove/omgidl-serialization) parses every
# record with its CRC, reads through the index, and decodes every message with the schema it
# declares: counts per channel equal `wmr-recording info`, values equal the SQLite rows field by
# field. The checker must also refuse a file with one byte changed. Bad input: a file that is not
# a recording, an existing output (without --force) are refused with exit 2 and named.
# Exit 77 (skipped) only where node or the npm packages are missing (tools/wmr setup installs them).
#   mcap.sh BIN_DIR TASK
set -uo pipefail
source "$(dirname "$0")/common.sh"
BIN="$1" TASK="$2"
JS="$(cd "$(dirname "$0")/../../tools/js" && pwd)"
command -v node > /dev/null || { echo "SKIP: node is missing (Debian: apt-get install nodejs; or tools/wmr setup)"; exit 77; }
[[ -d "$JS/node_modules/@mcap/core" ]] || { echo "SKIP: $JS/node_modules missing: run tools/wmr setup (npm ci)"; exit 77; }
WORK="$(mktemp -d /tmp/wmr-mcap-XXXXXX)"
trap 'rm -rf "$WORK"' EXIT

"$BIN/wmr-run" "$TASK" --record "$WORK/run.db" --quiet > "$WORK/run.log" 2>&1 \
  || { cat "$WORK/run.log"; fail "the run failed"; }
"$BIN/wmr-recording" export "$WORK/run.db" --mcap "$WORK/run.mcap" || fail "export --mcap failed"
"$BIN/wmr-recording" info "$WORK/run.db" > "$WORK/info.txt" || fail "info failed"
/usr/bin/python3 "$(dirname "$0")/mcap_expected.py" "$WORK/run.db" "$WORK/info.txt" "$WORK/expected.json" \
  || fail "could not read the recording"
node "$JS/check_mcap.mjs" "$WORK/run.mcap" "$WORK/expected.json" || fail "the MCAP file is not the recording"

# The checker can fail: one byte in the middle of the file (inside the chunk) changed.
cp "$WORK/run.mcap" "$WORK/bad.mcap"
/usr/bin/python3 -c 'import sys
b = bytearray(open(sys.argv[1], "rb").read()); b[len(b) // 2] ^= 0x40
open(sys.argv[1], "wb").write(bytes(b))' "$WORK/bad.mcap" || fail "could not corrupt the copy"
if node "$JS/check_mcap.mjs" "$WORK/bad.mcap" "$WORK/expected.json" > "$WORK/bad.log" 2>&1; then
  fail "a corrupted file passed the check"
fi
grep -q "Incorrect chunk CRC" "$WORK/bad.log" || { cat "$WORK/bad.log"; fail "the corrupted file was refused for another reason"; }

# Bad input, refused by name.
echo "not sqlite" > "$WORK/junk.db"
"$BIN/wmr-recording" export "$WORK/junk.db" --mcap "$WORK/junk.mcap" 2> "$WORK/junk.err"
[[ $? == 2 ]] && grep -q "junk.db" "$WORK/junk.err" || { cat "$WORK/junk.err"; fail "a non-recording was not refused (exit 2, named)"; }
[[ ! -e "$WORK/junk.mcap" ]] || fail "an output was left for a refused input"
"$BIN/wmr-recording" export "$WORK/run.db" --mcap "$WORK/run.mcap" 2> "$WORK/exists.err"
[[ $? == 2 ]] && grep -q "run.mcap: exists" "$WORK/exists.err" || { cat "$WORK/exists.err"; fail "an existing output was overwritten"; }
"$BIN/wmr-recording" export "$WORK/run.db" --mcap "$WORK/run.mcap" --force > /dev/null || fail "--force did not replace it"
"$BIN/wmr-recording" export "$WORK/run.db" --mcap "$WORK/x.mcap" --topics mario/nope 2> "$WORK/topic.err"
[[ $? == 2 ]] && grep -q "nope" "$WORK/topic.err" || { cat "$WORK/topic.err"; fail "an unknown topic was not refused"; }
shm_check || fail "Fast DDS files left in /dev/shm"
echo OK
