#!/usr/bin/env bash
# The match summary in a real window under Xvfb, driven by --script: it appears when a match
# ends (first to 3 in a copied data folder), counts the hits the score has, draws its chart,
# plays one of the hardest hits again at 1.0x without touching the match, saves the record
# under a typed name (a record `kumite replay --headless` verifies), and Rematch starts a new
# match; Menu opens the main menu, also after a match started from the command line, local
# or networked (a host window against a headless joiner on 127.0.0.1).
# Usage: summary_window_test.sh KUMITE_BINARY PNG_PROBE_BINARY DATA_DIR
set -u
kumite=$1
probe=$2
data=$3
scratch=$(mktemp -d)
xvfb_pid=""
trap '[[ -n $xvfb_pid ]] && kill "$xvfb_pid" 2>/dev/null; [[ -n ${KEEP:-} ]] && cp "$scratch"/*.png "$KEEP"/; rm -rf "$scratch"' EXIT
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
  timeout 300 "$kumite" --mute --size 960x540 --data "$scratch/data" --distance 0.7 "$@" >"$scratch/$name.out" 2>"$scratch/$name.err"
}
# The summary's buttons in the 960x540 window (s = 0.75; match_summary.cpp's layout); the
# report line says where they are, and the test checks that they are there.
rematch="285 433"; save="480 433"; menu="675 433"; hit1="645 292"

cat >"$scratch/s.txt" <<EOS
frame 1 click left head
frame 1 report
frame 40 report
frame 40 screenshot $scratch/summary.png
frame 41 click left $hit1
frame 43 report
frame 100 report
frame 101 click left $save
frame 102 press X
frame 102 press Y
frame 103 report
frame 103 press Enter
frame 104 click left $rematch
frame 106 report
frame 107 quit
EOS
run s --frames 400 --script "$scratch/s.txt" || fail "summary run failed: $(cat "$scratch/s.err")"
mapfile -t scripts < <(grep '^script ' "$scratch/s.out")
sums=("${scripts[@]}")
[[ ${#scripts[@]} -eq 6 ]] || fail "wanted 6 report lines: $(cat "$scratch/s.out")"
# During the match: no summary.
[[ $(field "${sums[0]}" summary) == 0 ]] || fail "the summary showed during the match: ${sums[0]}"
# At the end: the summary, its counts equal to the score, its buttons where the test clicks.
over=${scripts[1]}
[[ $(field "$over" result) == *_wins || $(field "$over" result) == draw ]] || fail "the match did not end by frame 40: $over"
s=${sums[1]}
[[ $(field "$s" summary) == 1 ]] || fail "no summary at the end of the match: $s"
[[ $(field "$s" summary_points) == "$(field "$over" score)" ]] || fail "the summary counted $(field "$s" summary_points), the score is $(field "$over" score)"
[[ $(field "$s" summary_hits) -ge 1 && $(field "$s" summary_strongest) -ge 1 ]] || fail "no hit counted: $s"
buttons=$(field "$s" summary_buttons)
for b in "rematch@${rematch/ /,}" "save@${save/ /,}" "menu@${menu/ /,}" "hit1@${hit1/ /,}"; do
  [[ ";$buttons;" == *";$b;"* ]] || fail "button $b not where the test clicks: $buttons"
done
# The picture: the panel's text and both fighters' lines in the chart (chart area x 210-495, y 255-383).
white=$("$probe" "$scratch/summary.png" near 255 255 255 40 172 75 788 465)
[[ $white -ge 1500 ]] || fail "the summary shows little text ($white white pixels)"
player=$("$probe" "$scratch/summary.png" shade 232 206 150 30 210 250 496 384)
[[ $player -ge 40 ]] || fail "the chart has no player-coloured line ($player pixels)"
# Watching the hardest hit again: an instant replay, then the summary again with the match untouched.
r=${scripts[2]}
[[ $(field "$r" instant_replay) == 1 && $(field "${sums[2]}" summary) == 0 ]] || fail "the hit button did not replay the hit: $r / ${sums[2]}"
after=${scripts[3]}
[[ $(field "$after" instant_replay) == 0 && $(field "${sums[3]}" summary) == 1 ]] || fail "the summary did not come back after the replay: $after"
[[ $(field "$after" live_frame) == "$(field "$over" live_frame)" && $(field "$after" score) == "$(field "$over" score)" ]] ||
  fail "the replay changed the match: before $over, after $after"
[[ $(field "${sums[3]}" summary_hits) == $(field "$s" summary_hits) ]] || fail "the replay's hits were counted again: ${sums[3]}"
# Save: the name field, typed, Enter: a record in the replays folder's saved folder, which verifies.
[[ $(field "${sums[4]}" summary_naming) == 1 ]] || fail "Save did not open the name field: ${sums[4]}"
saved=$(sed -n 's/^summary: saved to //p' "$scratch/s.out")
[[ $saved == "$XDG_DATA_HOME/kumite/replays/saved/match-"*"xy.kmr" && -s $saved ]] || fail "no saved record: $(grep '^summary:' "$scratch/s.out")"
if [[ -s $saved ]]; then
  "$kumite" replay "$saved" --headless --quiet --data "$scratch/data" >"$scratch/verify.out" 2>&1 || fail "the saved record does not verify: $(cat "$scratch/verify.out")"
fi
# Rematch: a new match, nothing counted, no summary.
re=${scripts[5]}
[[ $(field "$re" frame) -le 10 && $(field "$re" score) == 0:0 && $(field "$re" result) == running ]] || fail "Rematch did not start a new match: $re"
[[ $(field "${sums[5]}" summary) == 0 && $(field "${sums[5]}" summary_hits) == 0 ]] || fail "the summary stayed after Rematch: ${sums[5]}"

# Menu on the summary of a match started from the command line (not from the main menu):
# the main menu opens, the script going on in it, and what it chooses starts a new match.
cat >"$scratch/m.txt" <<EOS
frame 1 click left head
frame 40 click left $menu
frame 41 report
frame 42 press Enter
frame 45 report
frame 46 quit
EOS
run m --frames 400 --script "$scratch/m.txt" || fail "menu-button run failed: $(cat "$scratch/m.err")"
grep -q '^menu page=main selected=0 entry=Play_against_the_AI ' "$scratch/m.out" || fail "Menu did not open the main menu: $(cat "$scratch/m.out")"
grep -q '^menu: kumite --ai [123]$' "$scratch/m.out" || fail "the main menu after Menu did not start a match: $(cat "$scratch/m.out")"
[[ $(grep -c '^script ' "$scratch/m.out") -eq 1 ]] && grep '^script ' "$scratch/m.out" | grep -q ' score=0:0 ' ||
  fail "the menu's match did not run the rest of the script from a new match: $(cat "$scratch/m.out")"

# Menu on the summary of a network match started from the command line (`kumite host`):
# the main menu opens with the host window's options and the script goes on in it. The joiner
# is a headless bot; nothing leaves the machine (no router, no STUN).
export KUMITE_NO_DISCOVERY=1
# The match has to end by frame 300: the host's one punch, or the level-2 joiner's, which
# punches every 20 frames (level 1, every 90, left a loaded machine at 0:0 by frame 150 when
# the host window's time cap had cut its punch short).
cat >"$scratch/h.txt" <<EOS
frame 1 click left head
frame 300 report
frame 301 click left $menu
frame 302 report
frame 303 quit
EOS
timeout 200 "$kumite" host --port 0 --bind 127.0.0.1 --distance 0.7 --data "$scratch/data" --mute --size 960x540 \
  --script "$scratch/h.txt" >"$scratch/h.out" 2>"$scratch/h.err" &
host_pid=$!
port=""
for ((i = 0; i < 200; i++)); do
  port=$(grep -Eo 'UDP port [0-9]+' "$scratch/h.err" 2>/dev/null | grep -Eo '[0-9]+$' | head -n1)
  [[ -n $port ]] && break
  sleep 0.1
done
if [[ -z $port ]]; then
  fail "the host window never said its port: $(cat "$scratch/h.err")"
  kill "$host_pid" 2>/dev/null
else
  timeout 200 "$kumite" join "127.0.0.1:$port" --headless --ai 2 --threads 1 --data "$scratch/data" \
    >"$scratch/hj.out" 2>"$scratch/hj.err" &
  join_pid=$!
  wait "$host_pid" || fail "the host window failed: $(cat "$scratch/h.err")"
  wait "$join_pid"
  over=$(grep -m1 '^script ' "$scratch/h.out")
  [[ $(field "$over" result) == *_wins || $(field "$over" result) == draw ]] || fail "the network match did not end by frame 300: $over"
  grep -q '^menu page=main selected=0 entry=Play_against_the_AI ' "$scratch/h.out" ||
    fail "Menu on the host's summary did not open the main menu: $(cat "$scratch/h.out" "$scratch/h.err")"
fi

echo "$failures failure(s)"
[[ $failures -eq 0 ]]
