#!/usr/bin/env bash
# The main menu in a real window under Xvfb, driven by --script: it opens when kumite names
# no mode, reaches every mode (play, practice, tutorial, host, join, watch, replays) with keys
# and clicks, hands the rest of the script to the mode
# it starts, and its settings page writes the settings file.
# Usage: menu_window_test.sh KUMITE_BINARY PNG_PROBE_BINARY
set -u
kumite=$1
probe=$2
scratch=$(mktemp -d)
xvfb_pid=""
trap '[[ -n $xvfb_pid ]] && kill "$xvfb_pid" 2>/dev/null; rm -rf "$scratch"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# shellcheck source=xvfb.sh
source "$(dirname "$0")/xvfb.sh"
start_xvfb "$scratch" || exit $?
export HOME=$scratch/home XDG_CONFIG_HOME=$scratch/config
export KUMITE_NO_DISCOVERY=1  # the host below asks no router and no STUN server (nothing leaves the machine)
mkdir -p "$HOME"
conf=$XDG_CONFIG_HOME/kumite/kumite.conf
run() {
  local name=$1
  shift
  timeout 120 "$kumite" --mute --size 960x540 "$@" >"$scratch/$name.out" 2>"$scratch/$name.err"
}
# Rows of the 960x540 menu (s = 0.75): entry i is centred at y = (213 + 52 i) * 0.75, x = 480.
row() { echo "480 $(((213 + 52 * $1) * 3 / 4))"; }

# --- Keys: Right raises the AI level, Enter plays; the match gets the rest of the script.
cat >"$scratch/play.txt" <<EOS
frame 1 screenshot $scratch/menu.png
frame 1 report
frame 2 press Right
frame 3 report
frame 4 press Enter
frame 7 report
frame 8 quit
EOS
run play --script "$scratch/play.txt" || fail "menu play run failed: $(cat "$scratch/play.err")"
grep -q '^menu page=main selected=0 entry=Play_against_the_AI value=level_2$' "$scratch/play.out" || fail "menu did not open on Play: $(cat "$scratch/play.out")"
grep -q 'value=level_3$' "$scratch/play.out" || fail "Right did not raise the level"
grep -q '^menu: kumite --ai 3$' "$scratch/play.out" || fail "Enter did not choose 'kumite --ai 3'"
grep -q '^script frame=2 ' "$scratch/play.out" || fail "the match did not run the rest of the script: $(cat "$scratch/play.out")"
[[ $("$probe" "$scratch/menu.png" size) == "960 540" ]] || fail "no menu screenshot"
# The menu's white text: title and entries.
white=$("$probe" "$scratch/menu.png" near 255 255 255 40 160 30 800 520)
[[ $white -ge 400 ]] || fail "the menu shows little text ($white white pixels)"

# --- Clicks: Settings, the volume down to 80 (a click on it raises it, capped at 100), the palette, Back, Quit.
cat >"$scratch/settings.txt" <<EOS
frame 1 click left $(row 7)
frame 2 report
frame 3 click left $(row 4)
frame 3 press Left
frame 3 press Left
frame 4 click left $(row 2)
frame 5 screenshot $scratch/settings.png
frame 5 report
frame 6 click left $(row 7)
frame 7 report
frame 8 click left $(row 8)
EOS
run settings --script "$scratch/settings.txt" || fail "menu settings run failed: $(cat "$scratch/settings.err")"
grep -q '^menu page=settings selected=0 entry=Game_speed' "$scratch/settings.out" || fail "clicking Settings did not open it: $(cat "$scratch/settings.out")"
grep -q '^menu page=settings selected=2 entry=Palette value=colorblind$' "$scratch/settings.out" || fail "clicking Palette did not switch it"
grep -q '^menu page=main selected=7 entry=Settings' "$scratch/settings.out" || fail "Back did not return to the main page"
grep -q '^volume = 80$' "$conf" && grep -q '^palette = colorblind$' "$conf" || fail "the settings page did not save: $(cat "$conf" 2>&1)"
grep -q '^menu: ' "$scratch/settings.out" && fail "Quit started a mode"

# --- The next start reads them: the menu shows the saved AI level and palette.
printf 'frame 1 click left %s\nframe 2 press Down\nframe 2 press Down\nframe 3 report\nframe 3 press Esc\nframe 4 press Esc\n' \
  "$(row 7)" >"$scratch/again.txt"
run again --script "$scratch/again.txt" || fail "second menu run failed: $(cat "$scratch/again.err")"
grep -q '^menu page=settings selected=2 entry=Palette value=colorblind$' "$scratch/again.out" ||
  fail "the next start did not read the saved palette: $(cat "$scratch/again.out")"

# --- Join: type a name with keys, Enter joins it (on loopback; nobody answers, the script quits).
cat >"$scratch/join.txt" <<EOS
frame 1 press Down
frame 1 press Down
frame 1 press Down
frame 1 press Down
frame 1 press Enter
frame 2 report
$(i=3; for k in L O C A L H O S T; do echo "frame $i press $k"; done)
frame 4 report
frame 5 press Enter
frame 6 quit
EOS
run join --script "$scratch/join.txt"
grep -q '^menu page=join selected=0 entry=Address' "$scratch/join.out" || fail "Join did not open its page: $(cat "$scratch/join.out")"
grep -q '^menu: kumite join localhost$' "$scratch/join.out" || fail "Enter did not join the typed address: $(cat "$scratch/join.out" "$scratch/join.err")"
grep -q '^recent-hosts = localhost$' "$conf" || fail "the joined address was not remembered"

# --- Host: the port typed (Backspace clears it; a click would choose at once), Enter hosts; the host's window runs the script while it waits.
cat >"$scratch/host.txt" <<EOS
$(for i in 1 2 3; do echo "frame 1 press Down"; done)
$(for i in 1 2 3 4; do echo "frame 1 press Backspace"; done)
$(for k in 4 7 3 2 1; do echo "frame 1 press $k"; done)
frame 2 report
frame 2 press Enter
frame 3 report
frame 3 quit
EOS
run host --script "$scratch/host.txt"
grep -q '^menu page=main selected=3 entry=Host_a_match value=port_47321$' "$scratch/host.out" || fail "the port was not typed: $(cat "$scratch/host.out")"
grep -q '^menu: kumite host --port 47321$' "$scratch/host.out" || fail "Enter did not host on the port: $(cat "$scratch/host.out" "$scratch/host.err")"
# (Its script clock stands still until the match starts: the rest of the script is frame 3, the
# first after the menu's, which is the host window's frame 0.)
grep -q '^script frame=0 ' "$scratch/host.out" && grep -q 'waiting for a joiner on UDP port 47321' "$scratch/host.err" ||
  fail "the host's window did not open on the port: $(cat "$scratch/host.out" "$scratch/host.err")"

# --- Practice: Right picks the partner who blocks; the round runs with it.
cat >"$scratch/practice.txt" <<EOS
frame 1 press Down
frame 1 press Right
frame 2 report
frame 2 press Enter
frame 6 report
frame 7 quit
EOS
run practice --script "$scratch/practice.txt" || fail "menu practice run failed: $(cat "$scratch/practice.err")"
grep -q '^menu page=main selected=1 entry=Practice value=partner_blocks$' "$scratch/practice.out" || fail "Practice did not show the partner: $(cat "$scratch/practice.out")"
grep -q '^menu: kumite --practice block$' "$scratch/practice.out" || fail "Practice did not start 'kumite --practice block'"
grep -q '^script frame=' "$scratch/practice.out" || fail "the practice round did not run: $(cat "$scratch/practice.out")"

# --- Tutorial: a click starts it; its first step shows.
printf 'frame 1 click left %s\nframe 4 report\nframe 5 quit\n' "$(row 2)" >"$scratch/tutorial.txt"
run tutorial --script "$scratch/tutorial.txt" || fail "menu tutorial run failed: $(cat "$scratch/tutorial.err")"
grep -q '^menu: kumite --tutorial$' "$scratch/tutorial.out" || fail "Tutorial did not start 'kumite --tutorial': $(cat "$scratch/tutorial.out")"
grep -q ' tutorial_step=1 tutorial_of=6 tutorial_name=punch-head tutorial_done=0\b' "$scratch/tutorial.out" || fail "the tutorial did not start at its first step"

# --- Watch a match: the address typed, Enter spectates it (on loopback; nobody answers, the script quits).
cat >"$scratch/watch.txt" <<EOS
frame 1 click left $(row 5)
frame 2 report
$(i=3; for k in L O C A L H O S T; do echo "frame $i press $k"; done)
frame 4 press Enter
frame 5 quit
EOS
run watch --script "$scratch/watch.txt"
grep -q '^menu page=spectate selected=0 entry=Address' "$scratch/watch.out" || fail "Watch a match did not open its page: $(cat "$scratch/watch.out")"
grep -q '^menu: kumite spectate localhost$' "$scratch/watch.out" || fail "Enter did not spectate the typed address: $(cat "$scratch/watch.out" "$scratch/watch.err")"

# --- Replays: the matches played above were kept; the list shows them and plays the one chosen.
kept=$(ls "$HOME/.local/share/kumite/replays/"*.kmr 2>/dev/null | wc -l)
[[ $kept -ge 1 ]] || fail "no match kept in the replays folder"
cat >"$scratch/replays.txt" <<EOS
frame 1 click left $(row 6)
frame 2 report
frame 2 press Enter
frame 5 report
frame 6 quit
EOS
run replays --script "$scratch/replays.txt" || fail "menu replays run failed: $(cat "$scratch/replays.err")"
grep -q '^menu page=replays selected=0 entry=' "$scratch/replays.out" || fail "Replays did not list the records: $(cat "$scratch/replays.out")"
grep -q "^menu: kumite replay $HOME/.local/share/kumite/replays/.*\.kmr$" "$scratch/replays.out" || fail "Enter did not play the record: $(cat "$scratch/replays.out")"
grep -q '^script frame=' "$scratch/replays.out" || fail "the replay window did not run the rest of the script: $(cat "$scratch/replays.out" "$scratch/replays.err")"

# --- A named mode skips the menu.
printf 'frame 1 report\nframe 1 quit\n' >"$scratch/skip.txt"
run skip --ai 1 --script "$scratch/skip.txt" || fail "a named mode failed"
grep -q '^menu' "$scratch/skip.out" && fail "--ai 1 still opened the menu"
grep -q '^script frame=' "$scratch/skip.out" || fail "--ai 1 did not start the match"

echo "$failures failure(s)"
[[ $failures -eq 0 ]]
