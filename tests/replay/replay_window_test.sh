#!/usr/bin/env bash
# The replay window and the instant replay as a player meets them: the real kumite binary in
# a window on a private Xvfb server, driven by --script, checked through its report lines and
# its screenshots (png_probe).
# Usage: replay_window_test.sh KUMITE PNG_PROBE DATA_DIR   Exit 77 (skipped) without Xvfb.
set -u
kumite=$1 probe=$2 data=$3
scratch=$(mktemp -d)
xvfb_pid=""
keep=${KUMITE_KEEP_SCREENSHOTS:-}
trap '[[ -n $xvfb_pid ]] && kill "$xvfb_pid" 2>/dev/null; [[ -n $keep ]] && cp "$scratch"/*.png "$keep"/ 2>/dev/null; rm -rf "$scratch"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
command -v Xvfb >/dev/null || { echo "SKIP: Xvfb is not installed (Debian: xvfb)"; exit 77; }
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp 3>"$scratch/display" 2>"$scratch/xvfb.err" &
xvfb_pid=$!
for _ in $(seq 100); do [[ -s $scratch/display ]] && break; sleep 0.1; done
[[ -s $scratch/display ]] || { echo "FAIL: Xvfb did not start: $(cat "$scratch/xvfb.err")"; exit 1; }
export DISPLAY=":$(head -1 "$scratch/display")"
export XDG_DATA_HOME=$scratch/xdg

field() { grep -o " $2=[^ ]*" <<<"$1" | head -1 | cut -d= -f2; }   # field LINE NAME
report() { sed -n "$2p" "$scratch/$1.out"; }                       # report NAME N: the Nth report line
count() { "$probe" "$@"; }
expect_eq() { if [[ $2 == "$3" ]]; then echo "ok: $1: $2"; else fail "$1: $2, wanted $3"; fi; }
at_least() { if [[ $2 -ge $3 ]]; then echo "ok: $1: $2 (>= $3)"; else fail "$1: $2, wanted at least $3"; fi; }
at_most() { if [[ $2 -le $3 ]]; then echo "ok: $1: $2 (<= $3)"; else fail "$1: $2, wanted at most $3"; fi; }

# A scripted match to replay (it ends when a fighter reaches 100 points, after about 16 s).
timeout 120 "$kumite" --headless --scenario sparring --frames 900 --quiet --data "$data" --record "$scratch/r.kmr" >"$scratch/r.line" 2>&1 ||
  { echo "FAIL: no record: $(cat "$scratch/r.line")"; exit 1; }

# The window is 960x540: the HUD scale is 0.75, the timeline bar runs from x 13.5 to 946.5 at
# y 487.5..496.5; banner at the top centre. Script frames are display frames (1/30 s each).
bar="14 486 947 498"
banner="250 30 710 56"
player="232 206 150"
cat >"$scratch/replay.txt" <<S
frame 4 report
frame 5 screenshot $scratch/play.png
frame 6 press Space
frame 8 report
frame 10 screenshot $scratch/paused.png
frame 12 report
frame 13 press Right
frame 14 report
frame 15 screenshot $scratch/seek.png
frame 16 press 8
frame 17 press Space
frame 18 report
frame 28 report
frame 29 screenshot $scratch/fast.png
frame 30 click left 713 492
frame 31 press Space
frame 32 report
frame 33 screenshot $scratch/bar.png
frame 34 press ,
frame 35 report
frame 36 press Tab
frame 37 key W down
frame 47 key W up
frame 48 report
frame 49 screenshot $scratch/free.png
frame 50 press End
frame 51 report
frame 52 quit
S
timeout 300 "$kumite" replay "$scratch/r.kmr" --data "$data" --mute --size 960x540 --frames 200 --script "$scratch/replay.txt" \
  >"$scratch/replay.out" 2>"$scratch/replay.err" || fail "the replay window failed: $(cat "$scratch/replay.err")"
cat "$scratch/replay.out"
r1=$(report replay 1) r2=$(report replay 2) r3=$(report replay 3) r4=$(report replay 4) r5=$(report replay 5) r6=$(report replay 6)
r7=$(report replay 7) r8=$(report replay 8) r9=$(report replay 9) r10=$(report replay 10)
expect_eq "playing at 1x: frame after 4 display frames" "$(field "$r1" frame)" 4
expect_eq "paused" "$(field "$r2" paused)" 1
expect_eq "paused: the frame stands still" "$(field "$r3" frame)" "$(field "$r2" frame)"
expect_eq "Right seeks 5 s (150 frames) on" "$(field "$r4" frame)" $(($(field "$r3" frame) + 150))
expect_eq "key 8 is 4x" "$(field "$r5" speed)" 4.00
expect_eq "4x: 10 display frames show 40 frames" $(($(field "$r6" frame) - $(field "$r5" frame))) 40
last=$(field "$r1" replay_last) f=$(field "$r7" frame)
at_least "a click at 75% of the bar seeks to 3/4 of the record" "$f" $((last * 3 / 4 - 6))
at_most "a click at 75% of the bar seeks to 3/4 of the record" "$f" $((last * 3 / 4 + 6))
expect_eq "',' steps one frame back (and pauses)" "$(field "$r8" frame)" $((f - 1))
expect_eq "Tab shows the other side" "$(field "$r9" viewpoint)" 1
pan=$(field "$r9" pan)
[[ ${pan%.*} -ge 0 && $pan != 0.00 ]] && echo "ok: W moved the free camera ($pan m)" || fail "W did not move the camera: pan=$pan"
expect_eq "End seeks to the last frame" "$(field "$r10" frame)" "$last"
slowest=$(field "$r10" slowest_seek_ms)
echo "slowest seek in the window: $slowest ms (a number to read, not a target: kumite-bench seek measures that)"
# The screenshots show it: the played part of the bar grows with each seek, pausing shows
# PAUSED, the speed in the banner changes, the camera moved.
p_play=$(count "$scratch/play.png" shade $player 40 $bar) p_seek=$(count "$scratch/seek.png" shade $player 40 $bar)
p_bar=$(count "$scratch/bar.png" shade $player 40 $bar)
echo "played part of the bar (pixels): $p_play at frame 4, $p_seek after the seek, $p_bar after the click"
at_least "the bar after the seek is longer than at the start" "$p_seek" $((p_play + 500))
at_least "the bar after the click at 75% is longer still" "$p_bar" $((p_seek * 2))
at_least "PAUSED over the scene (white pixels)" "$(count "$scratch/paused.png" near 255 255 255 30 200 180 760 290)" \
  $(($(count "$scratch/play.png" near 255 255 255 30 200 180 760 290) + 300))
at_least "the banner changes with the speed (1x to 4x)" "$(count "$scratch/seek.png" diff "$scratch/fast.png" $banner)" 20
at_least "the free camera moved the picture" "$(count "$scratch/bar.png" diff "$scratch/free.png" 150 90 810 470)" 5000

# The instant replay in a local match: I at frame 40 replays frames 0..40 at 1x, then the
# match goes on from frame 40 exactly as a run without it.
cat >"$scratch/instant.txt" <<S
frame 40 report
frame 40 press I
frame 40 report
frame 60 report
frame 60 screenshot $scratch/instant.png
frame 95 report
S
cat >"$scratch/plain.txt" <<'S'
frame 40 report
frame 55 report
S
timeout 300 "$kumite" --ai 1 --mute --size 960x540 --frames 95 --data "$data" --script "$scratch/instant.txt" --screenshot "$scratch/after.png" \
  >"$scratch/instant.out" 2>"$scratch/instant.err" || fail "the instant replay run failed: $(cat "$scratch/instant.err")"
timeout 300 "$kumite" --ai 1 --mute --size 960x540 --frames 55 --data "$data" --script "$scratch/plain.txt" --screenshot "$scratch/plain.png" \
  >"$scratch/plain.out" 2>"$scratch/plain.err" || fail "the plain run failed: $(cat "$scratch/plain.err")"
cat "$scratch/instant.out"
i1=$(report instant 1) i2=$(report instant 2) i3=$(report instant 3) i4=$(report instant 4)
expect_eq "instant replay on" "$(field "$i2" instant_replay)" 1
expect_eq "it starts 40 frames back (the whole match so far)" "$(field "$i2" frame)" 0
expect_eq "the live match stands at frame 40" "$(field "$i2" live_frame)" 40
expect_eq "at 1x: 20 display frames later, frame 20" "$(field "$i3" frame)" 20
expect_eq "the live match still at 40" "$(field "$i3" live_frame)" 40
expect_eq "then the match goes on" "$(field "$i4" instant_replay)" 0
p2=$(report plain 2)
for k in frame score left right; do
  expect_eq "after the replay, $k as without it" "$(field "$i4" $k)" "$(field "$p2" $k)"
done
at_most "pixels of the fighters differing from a run without the replay" \
  "$(count "$scratch/after.png" diff "$scratch/plain.png" 150 200 810 470)" 0
at_least "INSTANT REPLAY banner" "$(count "$scratch/instant.png" near 255 255 255 30 270 110 690 140)" 200
ls "$XDG_DATA_HOME/kumite/replays/"*.kmr >/dev/null 2>&1 && echo "ok: the window kept its matches in \$XDG_DATA_HOME/kumite/replays" ||
  fail "no match kept in $XDG_DATA_HOME/kumite/replays"
[[ $(ls "$XDG_DATA_HOME/kumite/replays/" | wc -l) -eq 2 ]] || fail "wanted 2 kept matches, found: $(ls "$XDG_DATA_HOME/kumite/replays/")"
k=$(ls "$XDG_DATA_HOME/kumite/replays/"*.kmr | head -n1)
timeout 120 "$kumite" replay "$k" --headless --quiet --data "$data" >"$scratch/kept.out" 2>&1 || fail "the kept match does not verify: $(cat "$scratch/kept.out")"

[[ $failures -eq 0 ]] && echo "all passed" || echo "$failures failures"
[[ $failures -eq 0 ]]
