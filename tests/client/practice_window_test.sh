#!/usr/bin/env bash
# Practice and the tutorial in a real window under Xvfb, driven by --script.
# Practice: each sparring partner does only its one thing (guard: no task ever; block: moves
# its hands, never punches; punch: punches at the set rate, never blocks), the scores show,
# and nothing ends the round (the data folder's first-to-3 is passed and the round runs on).
# Tutorial: a script that does every step completes it, each step passing on the frame it
# was done; a script that skips a step stays on that step.
# Usage: practice_window_test.sh KUMITE_BINARY DATA_DIR
set -u
kumite=$1
data=$2
scratch=$(mktemp -d)
xvfb_pid=""
trap '[[ -n $xvfb_pid ]] && kill "$xvfb_pid" 2>/dev/null; rm -rf "$scratch"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# shellcheck source=xvfb.sh
source "$(dirname "$0")/xvfb.sh"
start_xvfb "$scratch" || exit $?
export XDG_CONFIG_HOME=$scratch/config XDG_DATA_HOME=$scratch/xdg
field() { grep -o " $2=[^ ]*" <<<"$1" | head -1 | cut -d= -f2; }  # field LINE NAME
cp -r "$data" "$scratch/data"
sed -i 's/^points_to_win = [0-9]*/points_to_win = 3/' "$scratch/data/params.kv"
run() {
  local name=$1
  shift
  timeout 400 "$kumite" --mute --size 960x540 --data "$scratch/data" "$@" >"$scratch/$name.out" 2>"$scratch/$name.err"
}
reports() { for ((f = $1; f <= $2; f++)); do echo "frame $f report"; done; }

# --- Punch: a punch every second (30 frames), alternating hands; the player only stands.
{ reports 1 130; echo "frame 131 quit"; } >"$scratch/punch.txt"
run punch --practice punch --punch-every 1 --distance 0.75 --frames 200 --script "$scratch/punch.txt" ||
  fail "punch practice failed: $(cat "$scratch/punch.err")"
starts=$(grep '^script ' "$scratch/punch.out" | awk '{ for (i = 1; i <= NF; i++) if ($i ~ /^opponent_(left|right)=punch/) { print $2; break } }' |
  cut -d= -f2 | awk 'NR == 1 || $1 != prev + 1 { print } { prev = $1 }')
n=$(wc -w <<<"$starts")
[[ $n -ge 3 ]] || fail "the punching partner punched $n times in 130 frames at one a second: $starts"
grep '^script ' "$scratch/punch.out" | grep -q 'opponent_[a-z]*=move' && fail "the punching partner blocked"
last=$(grep '^script ' "$scratch/punch.out" | tail -1)
[[ $(field "$last" result) == running ]] || fail "a practice round ended: $last"
echo "punching partner: punches starting at frames $(echo $starts), last: score=$(field "$last" score)"
grep -q 'practice' "$scratch/punch.err" && fail "practice said: $(cat "$scratch/punch.err")"

# --- Guard: the player punches on and on, past first-to-3; the partner gives itself no task.
{
  for f in 1 20 40 60 80 100; do echo "frame $f click left head"; echo "frame $((f + 10)) click right chest"; done
  reports 1 130
  echo "frame 131 quit"
} >"$scratch/guard.txt"
run guard --practice guard --distance 0.75 --frames 200 --script "$scratch/guard.txt" || fail "guard practice failed: $(cat "$scratch/guard.err")"
grep '^script ' "$scratch/guard.out" | grep -Eq 'opponent_(left|right)=(punch|move)' && fail "the guarding partner did something"
last=$(grep '^script ' "$scratch/guard.out" | tail -1)
mine=$(field "$last" score | cut -d: -f1)
[[ $mine -gt 3 && $(field "$last" result) == running ]] || fail "the round did not run on past 3 points: $last"
echo "guarding partner: score=$(field "$last" score) result=$(field "$last" result)"

# --- Block: the player punches; the partner covers and blocks, never punches.
run block --practice block --distance 0.75 --frames 200 --script "$scratch/guard.txt" || fail "block practice failed: $(cat "$scratch/block.err")"
grep '^script ' "$scratch/block.out" | grep -Eq 'opponent_(left|right)=punch' && fail "the blocking partner punched"
grep '^script ' "$scratch/block.out" | grep -Eq 'opponent_(left|right)=move' || fail "the blocking partner never moved a hand to block"
last=$(grep '^script ' "$scratch/block.out" | tail -1)
echo "blocking partner: score=$(field "$last" score) (against the guard: $(field "$(grep '^script ' "$scratch/guard.out" | tail -1)" score))"

# --- Bad practice options: exit 2 with the reason.
out=$(env -u DISPLAY "$kumite" --practice kick 2>&1); rc=$?
[[ $rc -eq 2 && $out == *"--practice must be guard, block or punch"* ]] || fail "--practice kick: exit $rc: $out"
out=$(env -u DISPLAY "$kumite" --practice guard --punch-every 2 2>&1); rc=$?
[[ $rc -eq 2 && $out == *"--punch-every goes with --practice punch"* ]] || fail "--punch-every with guard: exit $rc: $out"

# --- The tutorial, every step done by the script.
cat >"$scratch/tut.txt" <<EOS
frame 1 click left head
frame 30 click right chest
frame 60 drag left 0.05 0 0.2
frame 90 key W down
frame 100 key W up
frame 101 key S down
frame 111 key S up
frame 120 key D down
frame 124 key D up
frame 130 press +
frame 132 report
frame 132 screenshot $scratch/tutorial-done.png
frame 133 quit
EOS
run tut --tutorial --distance 0.75 --frames 300 --script "$scratch/tut.txt" || fail "tutorial run failed: $(cat "$scratch/tut.err")"
grep '^tutorial: ' "$scratch/tut.out"
for s in "1 done (punch-head)" "2 done (punch-chest)" "3 done (block)" "4 done (step)" "5 done (camera)" "6 done (speed)"; do
  grep -q "^tutorial: step $s at frame" "$scratch/tut.out" || fail "tutorial step $s not passed: $(cat "$scratch/tut.out")"
done
grep -q ' tutorial_step=6 tutorial_of=6 tutorial_name=done tutorial_done=1\b' "$scratch/tut.out" || fail "the tutorial was not done at the end: $(grep '^script' "$scratch/tut.out")"
# Each step passed after its action, never before it (frames: 1, 30, 60, 90-111, 120, 130).
at() { sed -n "s/^tutorial: step $1 done .* at frame \([0-9]*\)$/\1/p" "$scratch/tut.out"; }
[[ $(at 2) -ge 30 && $(at 3) -ge 60 && $(at 4) -ge 101 && $(at 5) -ge 120 && $(at 6) -ge 130 ]] ||
  fail "a step passed before its action: $(grep '^tutorial: ' "$scratch/tut.out" | tr '\n' ' ')"

# --- The same script without the chest punch: the tutorial stays on step 2 however much else is done.
grep -v 'click right chest' "$scratch/tut.txt" >"$scratch/skip.txt"
run skip --tutorial --distance 0.75 --frames 300 --script "$scratch/skip.txt" || fail "tutorial skip run failed: $(cat "$scratch/skip.err")"
grep -q '^tutorial: step 1 done' "$scratch/skip.out" || fail "step 1 not passed in the skipping run"
grep -q '^tutorial: step 2 done' "$scratch/skip.out" && fail "step 2 passed without the chest punch"
grep -q ' tutorial_step=2 tutorial_of=6 tutorial_name=punch-chest tutorial_done=0\b' "$scratch/skip.out" || fail "the skipping run was not held at step 2: $(grep '^script' "$scratch/skip.out")"

echo "$failures failure(s)"
[[ $failures -eq 0 ]]
