#!/usr/bin/env bash
# kumite-desync run as a program: its command line, and that its checks can fail. Each case
# is one ctest test (they run in parallel); every process is bounded by `timeout`; the peers
# of `match` listen on port 0 on 127.0.0.1 only.
# Usage: desync_test.sh CASE KUMITE_DESYNC DATA_DIR [LIBM_NUDGE]
#   CASE: cli synctest inject ai-synctest dump-diff preset-<name> no-snapshots verify faults-file
set -u
case_name=$1 desync=$2 data=$3 nudge=${4:-}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
run() {  # run SECONDS ARGS...: kumite-desync ARGS with stdout in $scratch/out, stderr in $scratch/err; sets rc
  local seconds=$1
  shift
  timeout "$seconds" "$desync" "$@" --data "$data" >"$scratch/out" 2>"$scratch/err"
  rc=$?
}
expect_rc() { [[ $rc -eq $1 ]] || fail "$2: exit $rc, expected $1; stdout: $(head -c 3000 "$scratch/out"); stderr: $(tail -c 1500 "$scratch/err")"; }
has() { grep -q -- "$1" "$scratch/out" || fail "$2: no '$1' in: $(head -c 3000 "$scratch/out")"; }
# json FILE FILTER: FILTER (jq) applied to the JSON FILE, raw; fails on a file that is not JSON.
json() { jq -r "$2" "$1"; }

# Short forms of the presets: enough frames for every fault and the 3 s after it.
preset_frames() {
  case $1 in
    clean | lossy | mobile) echo 240 ;;
    freeze | blackout) echo 330 ;;
    perturb-every-10s) echo 400 ;;
    kill-joiner) echo 600 ;;
    cross-build) echo 300 ;;
  esac
}

case $case_name in
cli)
  timeout 20 "$desync" --help >"$scratch/out" 2>&1 || fail "--help exited $?"
  for sub in synctest match verify dump diff fields; do
    grep -q "$sub" "$scratch/out" || fail "--help does not list $sub"
    timeout 20 "$desync" "$sub" --help >"$scratch/h" 2>&1 || fail "$sub --help exited $?"
  done
  grep -q "perturb-every-10s" "$scratch/h" 2>/dev/null || timeout 20 "$desync" match --help | grep -q "perturb-every-10s" || fail "match --help does not list the presets"
  for args in "bogus" "synctest --frames 0" "synctest --check-distance 0" "synctest --ai 4,1" "synctest --inject nope:1:3" \
              "synctest --inject f0.rail.vel:1" "synctest --frames 10 --inject f0.rail.vel:1:50" "match --preset nope" \
              "match --preset clean --faults x" "match --faults /nonexistent" "dump" "diff onlyone" "synctest --bogus"; do
    # shellcheck disable=SC2086
    timeout 20 "$desync" $args --data "$data" >"$scratch/out" 2>"$scratch/err"
    rc=$?
    [[ $rc -eq 2 ]] || fail "'$args' exited $rc, expected 2"
    grep -q "kumite-desync" "$scratch/err" || fail "'$args' printed no message: $(cat "$scratch/err")"
  done
  run 20 dump /nonexistent/state
  expect_rc 3 "dump of a missing file"
  echo "garbage" >"$scratch/bad.txt"
  run 20 dump "$scratch/bad.txt"
  expect_rc 3 "dump of a malformed file"
  run 20 fields
  expect_rc 0 "fields"
  has "f1.upper_arm_r.vel.y" "fields lists the bone fields"
  printf 'frames 10\nfreeze host at=1\n' >"$scratch/f.txt"
  run 20 match --faults "$scratch/f.txt"
  expect_rc 2 "a fault script without for="
  grep -q "f.txt:2" "$scratch/err" || fail "the fault script error names no line: $(cat "$scratch/err")"
  ;;
synctest)
  run 120 synctest --frames 150 --seed 3 --check-distance 8 --json "$scratch/s.json"
  expect_rc 0 "synctest of random actions"
  has "passed: every state matched bit for bit" "synctest"
  has "rollback of 8 frames: 143 frames" "synctest rollback count"
  grep -Eq '^frame=150 hash=[0-9a-f]{16} score=' "$scratch/out" || fail "no final line: $(cat "$scratch/out")"
  [[ $(json "$scratch/s.json" '.subcommand == "synctest" and .passed') == true ]] || fail "JSON: $(cat "$scratch/s.json")"
  ;;
ai-synctest)
  run 200 synctest --frames 40 --ai 1,2 --threads 1 --check-distance 4
  expect_rc 0 "synctest with AI commanders"
  has "the AI session's World: 40 frames" "synctest --ai"
  ;;
inject)
  # The test of the test: one field changed after a load must stop the run at that frame,
  # naming that field, with both states dumped.
  run 120 synctest --frames 100 --seed 2 --inject f1.upper_arm_r.vel.y:1e-6:42 --dump-dir "$scratch/dumps" --json "$scratch/i.json"
  expect_rc 1 "synctest --inject"
  has "FAILED at frame 42: fresh World: load, then save" "synctest --inject frame"
  has "f1.upper_arm_r.vel.y (fighter 1, upper_arm_r, angular velocity y)" "synctest --inject field"
  [[ $(json "$scratch/i.json" .failure.frame) == 42 ]] || fail "JSON failure frame: $(cat "$scratch/i.json")"
  [[ $(json "$scratch/i.json" '.failure.differences[0].key') == f1.upper_arm_r.vel.y ]] || fail "JSON failure field"
  [[ $(json "$scratch/i.json" '.failure.differences | length') == 1 ]] || fail "more than the injected field differs"
  [[ -f $scratch/dumps/synctest-frame42-expected.txt && -f $scratch/dumps/synctest-frame42-got.txt ]] || fail "no dumps: $(ls "$scratch/dumps")"
  ;;
dump-diff)
  run 120 synctest --frames 60 --inject f0.rail.pos:0.002:30 --dump-dir "$scratch/d"
  expect_rc 1 "synctest --inject for the dumps"
  a=$scratch/d/synctest-frame30-expected.txt b=$scratch/d/synctest-frame30-got.txt
  run 20 diff "$a" "$b" --json "$scratch/diff.json"
  expect_rc 1 "diff of two different states"
  has "1 field differs" "diff count"
  has "f0.rail.pos (fighter 0, rail, position)" "diff names the field"
  has "bodies up to 2 mm apart" "diff measures the drift"
  # The JSON: the one field, and its values exact (the difference written is b - a to the bit).
  [[ $(json "$scratch/diff.json" '.fields == 1 and .differences[0].key == "f0.rail.pos" and .differences[0].b - .differences[0].a == .differences[0].diff and .differences[0].diff != 0') == true ]] ||
    fail "diff JSON: $(cat "$scratch/diff.json")"
  run 20 diff "$a" "$a"
  expect_rc 0 "diff of a state with itself"
  has "identical" "diff of identical states"
  run 20 dump "$a"
  expect_rc 0 "dump"
  cmp -s "$scratch/out" "$a" || fail "dump of a text dump does not give it back"
  ;;
preset-*)
  preset=${case_name#preset-}
  extra=()
  if [[ $preset == cross-build ]]; then
    # The joiner with another C library's math (one ulp off glibc's): real floating-point drift
    # from one build, which every hash check finds and the host's snapshots repair.
    printf '#!/bin/sh\nLD_PRELOAD=%s exec %s "$@"\n' "$nudge" "$(dirname "$desync")/kumite" >"$scratch/nudged-kumite"
    chmod +x "$scratch/nudged-kumite"
    extra=(--peer-binary "$(dirname "$desync")/kumite" --peer-binary "$scratch/nudged-kumite")
  fi
  run 200 match --preset "$preset" --frames "$(preset_frames "$preset")" --work-dir "$scratch/w" --svg "$scratch/t.svg" \
    --json "$scratch/m.json" "${extra[@]}"
  expect_rc 0 "match --preset $preset"
  has "^passed" "match --preset $preset"
  grep -q "<svg" "$scratch/t.svg" || fail "no timeline picture"
  [[ $(json "$scratch/m.json" .passed) == true ]] || fail "JSON passed"
  [[ $(json "$scratch/m.json" '.peers.host.timeline | length > 10') == true ]] || fail "JSON holds no timeline"
  if [[ $preset == cross-build ]]; then
    [[ $(json "$scratch/m.json" '.drift.desyncs > 0') == true ]] || fail "the nudged math library made no drift"
  fi
  ;;
no-snapshots)
  # The checks can fail: with the host's snapshots off, an injected drift stays uncorrected.
  run 200 match --preset perturb-every-10s --frames 200 --no-snapshots --work-dir "$scratch/w" --json "$scratch/m.json"
  expect_rc 1 "match --no-snapshots"
  has "FAIL  every injected drift is detected at the next hash check and corrected" "no-snapshots check"
  has "never corrected" "no-snapshots figure"
  has "^FAILED" "no-snapshots summary"
  [[ $(json "$scratch/m.json" .passed) == false ]] || fail "JSON passed"
  ;;
verify)
  run 200 match --preset perturb-every-10s --frames 200 --work-dir "$scratch/w"
  expect_rc 0 "match for the records"
  run 60 verify "$scratch/w/join.kmr" --json "$scratch/v.json"
  expect_rc 0 "verify of the joiner's record"
  has "verified" "verify"
  [[ $(json "$scratch/v.json" '.passed and .hashes_checked > 0') == true ]] || fail "verify JSON"
  # The host's record holds the drift injected on the host at frame 100: the re-simulation
  # disagrees there, and the players logged that desync.
  run 60 verify "$scratch/w/host.kmr" --json "$scratch/vh.json"
  expect_rc 0 "verify of the host's record"
  has "a desync the players logged" "verify explains the host's drift"
  [[ $(json "$scratch/vh.json" '.passed and .explained > 0 and .first_unexplained == null and .disagreement_count > 0 and (.disagreements[0].text | length) > 0 and (.recorded_desyncs | length) > 0') == true ]] ||
    fail "verify JSON of the host's record: $(cat "$scratch/vh.json")"
  head -c 200 "$scratch/w/host.kmr" >"$scratch/cut.kmr"
  run 60 verify "$scratch/cut.kmr"
  expect_rc 3 "verify of a truncated record"
  # A record whose actions were changed after the fact (its checksum made to match again)
  # must disagree at its first hash check after the change.
  python3 - "$scratch/w/host.kmr" "$scratch/bad.kmr" <<'PY'
import struct, sys
b = bytearray(open(sys.argv[1], 'rb').read())
# record_file.h: magic 4, version 2, program text (u16 + bytes), model hash 8, recorder 1, entries u32
assert b[:4] == b'KMRC' and struct.unpack_from('<H', b, 4)[0] == 2
p = 6
p += 2 + struct.unpack_from('<H', b, p)[0] + 8 + 1
n = struct.unpack_from('<I', b, p)[0]
p += 4
target = 10
for _ in range(n):
    size = struct.unpack_from('<I', b, p)[0]
    e = p + 4
    p = e + size
    if b[e] != 3:  # match_stream.h: Frames = 3, first_frame u32, count u16, then the frames
        continue
    first, count = struct.unpack_from('<IH', b, e + 1)
    if not first <= target < first + count:
        continue
    q = e + 7
    for f in range(first, target):
        q += 72                      # both fighters' actions (2 x 18 int16)
        q += 1 + (268 if b[q] else 0)  # the tasks (4 x 67 bytes), when they changed
    b[q] ^= 0x40                     # fighter 0's first target
    break
else:
    sys.exit('no Frames entry holds frame %d' % target)
h = 0xcbf29ce484222325               # FNV-1a 64 of every byte before the checksum
for c in b[:-8]:
    h = ((h ^ c) * 0x100000001b3) & 0xffffffffffffffff
struct.pack_into('<Q', b, len(b) - 8, h)
open(sys.argv[2], 'wb').write(b)
PY
  run 60 verify "$scratch/bad.kmr" --json "$scratch/vb.json"
  expect_rc 1 "verify of a tampered record"
  has "FIRST DISAGREES at frame 30" "verify names the first disagreeing check"
  [[ $(json "$scratch/vb.json" '.passed == false and .first_unexplained == 30 and .disagreements[0].frame == 30') == true ]] ||
    fail "verify JSON of the tampered record: $(cat "$scratch/vb.json")"
  ;;
*)
  echo "unknown case $case_name"
  exit 2
  ;;
esac
((failures == 0)) && echo "kumite-desync $case_name: ok"
exit $((failures > 0))
