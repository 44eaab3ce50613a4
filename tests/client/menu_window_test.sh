#!/usr/bin/env bash
# The main menu in a real window under Xvfb, driven by --script: it opens when kumite names
# no mode, reaches the modes with keys and clicks, hands the rest of the script to the mode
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
frame 1 click left $(row 3)
frame 2 report
frame 3 click left $(row 4)
frame 3 press Left
frame 3 press Left
frame 4 click left $(row 2)
frame 5 screenshot $scratch/settings.png
frame 5 report
frame 6 click left $(row 6)
frame 7 report
frame 8 click left $(row 4)
EOS
run settings --script "$scratch/settings.txt" || fail "menu settings run failed: $(cat "$scratch/settings.err")"
grep -q '^menu page=settings selected=0 entry=Game_speed' "$scratch/settings.out" || fail "clicking Settings did not open it: $(cat "$scratch/settings.out")"
grep -q '^menu page=settings selected=2 entry=Palette value=colorblind$' "$scratch/settings.out" || fail "clicking Palette did not switch it"
grep -q '^menu page=main selected=3 entry=Settings' "$scratch/settings.out" || fail "Back did not return to the main page"
grep -q '^volume = 80$' "$conf" && grep -q '^palette = colorblind$' "$conf" || fail "the settings page did not save: $(cat "$conf" 2>&1)"
grep -q '^menu: ' "$scratch/settings.out" && fail "Quit started a mode"

# --- The next start reads them: the menu shows the saved AI level and palette.
printf 'frame 1 click left %s\nframe 2 press Down\nframe 2 press Down\nframe 3 report\nframe 3 press Esc\nframe 4 press Esc\n' \
  "$(row 3)" >"$scratch/again.txt"
run again --script "$scratch/again.txt" || fail "second menu run failed: $(cat "$scratch/again.err")"
grep -q '^menu page=settings selected=2 entry=Palette value=colorblind$' "$scratch/again.out" ||
  fail "the next start did not read the saved palette: $(cat "$scratch/again.out")"

# --- Join: type a name with keys, Enter joins it (on loopback; nobody answers, the script quits).
cat >"$scratch/join.txt" <<EOS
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

# --- A named mode skips the menu.
printf 'frame 1 report\nframe 1 quit\n' >"$scratch/skip.txt"
run skip --ai 1 --script "$scratch/skip.txt" || fail "a named mode failed"
grep -q '^menu' "$scratch/skip.out" && fail "--ai 1 still opened the menu"
grep -q '^script frame=' "$scratch/skip.out" || fail "--ai 1 did not start the match"

echo "$failures failure(s)"
[[ $failures -eq 0 ]]
