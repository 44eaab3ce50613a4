#!/usr/bin/env bash
# The client as a player meets it: the real kumite binary in a real window on a private Xvfb
# server, driven by --script (synthetic mouse and key events through the same path as real
# ones), checked through its --screenshot PNGs (png_probe) and the script's report lines.
# Usage: window_test.sh KUMITE_BINARY PNG_PROBE_BINARY DATA_DIR
# Exit 77 (skipped) when Xvfb is not installed (Debian: xvfb).
set -u
kumite=$1
probe=$2
data=$3
scratch=$(mktemp -d)
xvfb_pid=""
trap '[[ -n $xvfb_pid ]] && kill "$xvfb_pid" 2>/dev/null; rm -rf "$scratch"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# shellcheck source=xvfb.sh
source "$(dirname "$0")/xvfb.sh"
start_xvfb "$scratch" || exit $?
# The player's settings file must not change what the tests see (nor the tests write it).
export XDG_CONFIG_HOME="$scratch/config"
export XDG_DATA_HOME="$scratch/xdg"  # the window keeps its matches there, not in the real home

# The window is 960x540 (s = 0.75 of the 720-line layout). Regions are x0 y0 x1 y1.
size=960x540
scene="150 90 810 490"   # where the fighters stand, clear of the HUD panels and the sky's top
score="0 0 240 80"       # the local fighter's score panel, top left
# Colours (src/client/palette.cpp): fighters and highlights, standard and colour-blind.
player="232 206 150"; opponent="64 104 196"; wine="170 30 70"
green="40 210 70"; red="235 40 40"; yellow="255 220 40"; blue="0 114 178"

# run NAME ARGS...: kumite muted in a 960x540 window; stdout to NAME.out, stderr to NAME.err.
run() {
  local name=$1
  shift
  timeout 300 "$kumite" --mute --size "$size" "$@" >"$scratch/$name.out" 2>"$scratch/$name.err"
}
count() { "$probe" "$@"; }                   # png_probe FILE QUERY ...
field() { grep -o " $2=[^ ]*" <<<"$1" | head -1 | cut -d= -f2; }  # field LINE NAME
line() { sed -n "$2p" "$scratch/$1.out"; }   # line NAME N: the Nth report line
at_least() { if [[ $2 -ge $3 ]]; then echo "ok: $1: $2 (>= $3)"; else fail "$1: $2, wanted at least $3"; fi; }
at_most() { if [[ $2 -le $3 ]]; then echo "ok: $1: $2 (<= $3)"; else fail "$1: $2, wanted at most $3"; fi; }
expect_field() { [[ $(field "$2" "$3") == "$4" ]] || fail "$1: $3=$(field "$2" "$3"), wanted $4 (line: $2)"; }

# --- Without a display: one readable line and exit 4, never SFML's abort.
out=$(env -u DISPLAY "$kumite" 2>&1); rc=$?
[[ $rc -eq 4 ]] || fail "no DISPLAY: exit $rc, wanted 4"
[[ $out == "kumite: no display available (DISPLAY is not set); try 'kumite --headless'" ]] || fail "no DISPLAY said: $out"
out=$(DISPLAY=:4242 "$kumite" 2>&1); rc=$?
[[ $rc -eq 4 && $out == *"cannot open display ':4242'"* ]] || fail "bad DISPLAY: exit $rc: $out"

# --- Bad command lines and scripts: exit 2 with the reason, before any window.
expect_usage() {
  local pattern=$1
  shift
  local out rc
  out=$(env -u DISPLAY "$kumite" "$@" 2>&1); rc=$?
  [[ $rc -eq 2 && $out == *"$pattern"* ]] || fail "kumite $*: exit $rc, wanted 2 and '$pattern'; got: $out"
}
expect_usage "unrecognised option '--frobnicate'" --frobnicate
expect_usage "--speed must be between 0.12 and 1.0" --speed 5
expect_usage "--palette must be standard or colorblind" --palette sepia
expect_usage "--size must be WxH" --size 10x
printf 'frame 1 report\nframe 2 click middle head\n' >"$scratch/bad.txt"
expect_usage "bad.txt:2: expected the mouse button (left, right), got 'middle'" --script "$scratch/bad.txt"
expect_usage "cannot read the script" --script "$scratch/none.txt"
out=$("$kumite" --help 2>&1) || fail "--help failed"
[[ $out == *"--swap-buttons"* && $out == *"T / V / C"* ]] || fail "--help lacks the options or the controls"

# --- The start of a match: not blank, both fighters, the score drawn; runs repeat exactly.
run base --frames 3 --screenshot "$scratch/base.png" || fail "base run failed: $(cat "$scratch/base.err")"
run again --frames 3 --screenshot "$scratch/again.png" || fail "second base run failed"
run nohud --frames 3 --no-hud --screenshot "$scratch/nohud.png" || fail "--no-hud run failed"
[[ $(count "$scratch/base.png" size) == "960 540" ]] || fail "screenshot size $(count "$scratch/base.png" size)"
at_least "colours in the start screenshot" "$(count "$scratch/base.png" colours)" 1000
at_least "player-coloured pixels" "$(count "$scratch/base.png" shade $player 30 $scene)" 3000
at_least "opponent-coloured pixels" "$(count "$scratch/base.png" shade $opponent 30 $scene)" 3000
at_most "punch-green pixels before any punch" "$(count "$scratch/base.png" shade $green 40 $scene)" 20
at_least "white score digits in the score panel" "$(count "$scratch/base.png" near 255 255 255 40 $score)" 60
at_most "white pixels in the score panel with --no-hud" "$(count "$scratch/nohud.png" near 255 255 255 40 $score)" 5
at_most "pixels differing between two identical runs" "$(count "$scratch/base.png" diff "$scratch/again.png")" 0

# --- A left click on the opponent's head: the left hand punches it, both glow green.
printf 'frame 1 click left head\nframe 1 report\n' >"$scratch/punch.txt"
run punch --frames 3 --script "$scratch/punch.txt" --screenshot "$scratch/punch.png" || fail "punch run failed"
l=$(line punch 1)
expect_field "left click on the head" "$l" left punch:head
expect_field "left click on the head" "$l" right guard
at_least "punch-green pixels while the punch is under way" "$(count "$scratch/punch.png" shade $green 40 $scene)" 200
# --swap-buttons: the same click drives the right hand.
run swap --frames 1 --swap-buttons --script "$scratch/punch.txt" || fail "swap run failed"
l=$(line swap 1)
expect_field "left click with --swap-buttons" "$l" right punch:head
expect_field "left click with --swap-buttons" "$l" left guard
# The colour-blind palette: blue instead of green, and its own opponent colour.
run cb --frames 3 --palette colorblind --script "$scratch/punch.txt" --screenshot "$scratch/cb.png" ||
  fail "colorblind run failed"
at_least "colour-blind punch-blue pixels" "$(count "$scratch/cb.png" shade $blue 30 $scene)" 200
at_most "green pixels with the colour-blind palette" "$(count "$scratch/cb.png" shade $green 40 $scene)" 20
at_least "colour-blind opponent pixels" "$(count "$scratch/cb.png" shade $wine 30 $scene)" 2000
at_most "standard opponent blue with the colour-blind palette" "$(count "$scratch/cb.png" shade $opponent 30 $scene)" 100

# --- A/D orbit the camera at real-time speed; T and V pick the top and side views.
cat >"$scratch/camera.txt" <<'SCRIPT'
frame 1 report
frame 1 key A down
frame 3 key A up
frame 3 report
frame 3 screenshot CAMERA_PNG
frame 3 press T
frame 3 report
frame 3 press V
frame 3 report
SCRIPT
sed -i "s|CAMERA_PNG|$scratch/camera.png|" "$scratch/camera.txt"
run camera --frames 3 --script "$scratch/camera.txt" || fail "camera run failed: $(cat "$scratch/camera.err")"
y0=$(field "$(line camera 1)" yaw); y1=$(field "$(line camera 2)" yaw)
# Held for 2 frames = 2/30 s of game time = 1/3 s of wall time at 0.2x, at 1.75 rad/s: 33.4°.
awk -v a="$y0" -v b="$y1" 'BEGIN { d = a - b; exit !(d > 30 && d < 37) }' ||
  fail "A turned the camera from yaw $y0 to $y1, wanted about 33 degrees less"
at_least "pixels changed by turning the camera" "$(count "$scratch/camera.png" diff "$scratch/base.png")" 20000
expect_field "T" "$(line camera 3)" view top
expect_field "V" "$(line camera 4)" view side

# --- Dragging the right hand: a Move task and its yellow line; W/S, speed keys, Esc.
cat >"$scratch/drag.txt" <<'SCRIPT'
frame 1 drag right 0 -0.05 0.12
frame 1 report
frame 1 key W down
frame 1 report
frame 2 screenshot DRAG_PNG
frame 2 key W up
frame 2 press 1
frame 2 report
frame 2 press +
frame 2 press Esc
frame 2 report
frame 2 screenshot HELP_PNG
frame 2 press Esc
frame 2 report
SCRIPT
sed -i "s|DRAG_PNG|$scratch/drag.png|; s|HELP_PNG|$scratch/help.png|" "$scratch/drag.txt"
run drag --frames 2 --script "$scratch/drag.txt" || fail "drag run failed: $(cat "$scratch/drag.err")"
l=$(line drag 1)
[[ $(field "$l" right) == move:* ]] || fail "dragging the right hand gave right=$(field "$l" right), wanted a move"
expect_field "W held" "$(line drag 2)" rail 1
l=$(line drag 3)
expect_field "W released" "$l" rail 0
expect_field "key 1" "$l" speed 0.12
l=$(line drag 4)
expect_field "+ after 1" "$l" speed 0.16
expect_field "Esc" "$l" paused 1
expect_field "Esc" "$l" help 1
expect_field "Esc again" "$(line drag 5)" paused 0
at_least "yellow Move-line pixels" "$(count "$scratch/drag.png" shade $yellow 40 $scene)" 40
at_most "yellow pixels before any Move" "$(count "$scratch/base.png" shade $yellow 40 $scene)" 10
at_least "yellow key names on the Esc help screen" "$(count "$scratch/help.png" near 240 228 66 60 $scene)" 300

# --- The crouch: F held ducks the own fighter down to its lower limit (the state's crouch
# position, data/character.kv [crouch] lower = -0.30), E held brings it back to standing.
cat >"$scratch/crouch.txt" <<'SCRIPT'
frame 1 report
frame 1 key F down
frame 14 report
frame 14 key F up
frame 15 key E down
frame 30 report
frame 30 key E up
frame 31 report
SCRIPT
run crouch --frames 31 --speed 1.0 --script "$scratch/crouch.txt" || fail "crouch run failed: $(cat "$scratch/crouch.err")"
expect_field "before F" "$(line crouch 1)" crouch_pos 0.000
l=$(line crouch 2)
expect_field "F held" "$l" crouch -1
expect_field "F held 13 frames" "$l" crouch_pos -0.300
l=$(line crouch 3)
expect_field "E held" "$l" crouch 1
expect_field "E held 15 frames" "$l" crouch_pos 0.000
expect_field "E released" "$(line crouch 4)" crouch 0

# --- A curved punch: a drag from the own hand released on the chest; its path drawn in the
# punch colour. Paused with Space first, so both pictures show the same frozen moment: the
# straight punch's green (hand and target) against the curved one's (the same, and the path).
for kind in straight curved; do
  if [[ $kind == straight ]]; then gesture="frame 0 click right chest"; else gesture="frame 0 drag right 0.05 0 -0.25 to chest"; fi
  printf 'frame 0 press Space\n%s\nframe 0 report\nframe 0 screenshot %s\nframe 0 quit\n' "$gesture" "$scratch/$kind.png" >"$scratch/$kind.txt"
  run "$kind" --frames 1 --script "$scratch/$kind.txt" || fail "$kind punch run failed: $(cat "$scratch/$kind.err")"
done
expect_field "click on the chest" "$(line straight 1)" right punch:chest
expect_field "drag from the right hand onto the chest" "$(line curved 1)" right curve:chest
straight_green=$(count "$scratch/straight.png" shade $green 40 $scene)
curved_green=$(count "$scratch/curved.png" shade $green 40 $scene)
at_least "green path pixels of the curved punch (beyond the straight punch's $straight_green)" "$((curved_green - straight_green))" 60

# --- Close in, punch: a hit lands within a few frames; its target turns red, the score shows.
{
  echo "frame 1 click left head"
  for f in $(seq 2 10); do echo "frame $f report"; echo "frame $f screenshot $scratch/hit-$f.png"; done
} >"$scratch/hit.txt"
run hit --distance 0.7 --frames 10 --script "$scratch/hit.txt" || fail "hit run failed: $(cat "$scratch/hit.err")"
first=""
for f in $(seq 2 10); do
  s=$(field "$(grep "frame=$f " "$scratch/hit.out")" score)
  if [[ $s != "0:0" ]]; then first=$f; break; fi
done
if [[ -z $first ]]; then
  fail "no hit in 10 frames at 0.7 m: $(tail -1 "$scratch/hit.out")"
else
  echo "first hit at frame $first: $(grep "frame=$first " "$scratch/hit.out")"
  at_least "red pixels on the frame of the first hit ($first)" "$(count "$scratch/hit-$first.png" shade $red 40 $scene)" 300
  at_most "red pixels before it" "$(count "$scratch/hit-2.png" shade $red 40 $scene)" 20
fi

# --- The end of a match (first to 3 in a copied data folder, so that any scoring hit of
# either side ends it): the match summary; R restarts.
cp -r "$data" "$scratch/data"
sed -i 's/^points_to_win = [0-9]*/points_to_win = 3/' "$scratch/data/params.kv"
printf 'frame 1 click left head\nframe 12 report\nframe 12 screenshot %s\nframe 12 press R\nframe 12 report\n' \
  "$scratch/over.png" >"$scratch/over.txt"
run over --data "$scratch/data" --distance 0.7 --frames 12 --script "$scratch/over.txt" ||
  fail "match-over run failed: $(cat "$scratch/over.err")"
l=$(line over 1)
[[ $(field "$l" result) == *_wins || $(field "$l" result) == draw ]] || fail "no winner after 12 frames at first to 3: $l"
at_least "white points line on the match summary" "$(count "$scratch/over.png" near 255 255 255 40 300 115 660 150)" 100
at_most "white pixels there during the match" "$(count "$scratch/base.png" near 255 255 255 40 300 115 660 150)" 10
l=$(line over 2)
expect_field "R after the match" "$l" frame 0
expect_field "R after the match" "$l" score 0:0
expect_field "R after the match" "$l" result running

# --- Real time (no --frames): the loop runs at display rate and the match advances; quit ends it.
printf 'frame 3 report\nframe 3 quit\n' >"$scratch/quit.txt"
run live --speed 1 --script "$scratch/quit.txt" || fail "live run failed: $(cat "$scratch/live.err")"
expect_field "live play" "$(line live 1)" frame 3

# --- Sound on, no sound card: not an error, one line at most, no ALSA noise.
timeout 120 "$kumite" --size "$size" --frames 0 --screenshot "$scratch/sound.png" >/dev/null 2>"$scratch/sound.err" ||
  fail "a run with sound failed: $(cat "$scratch/sound.err")"
at_most "stderr lines of a run with sound" "$(wc -l <"$scratch/sound.err")" 1
# A screenshot that cannot be written: exit 1 with the reason.
run unwritable --frames 0 --screenshot "$scratch/no/such/dir/x.png"
rc=$?
[[ $rc -eq 1 ]] && grep -q "cannot write the screenshot" "$scratch/unwritable.err" ||
  fail "unwritable screenshot: exit $rc: $(cat "$scratch/unwritable.err")"

echo "$failures failure(s)"
[[ $failures -eq 0 ]]
