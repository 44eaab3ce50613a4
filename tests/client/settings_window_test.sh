#!/usr/bin/env bash
# The settings a player makes, in a real window under Xvfb driven by --script: changes made
# in one run (game speed key, F11 fullscreen) are saved to $XDG_CONFIG_HOME/kumite/kumite.conf
# and read by the next run, the command line overrides them, key bindings from the file
# drive the game, F12 writes a timestamped PNG to the pictures folder and says where, and a
# HUD without any font refuses to start.
# Usage: settings_window_test.sh KUMITE_BINARY PNG_PROBE_BINARY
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
mkdir -p "$HOME" "$XDG_CONFIG_HOME"
printf 'XDG_PICTURES_DIR="$HOME/Bilder"\n' >"$XDG_CONFIG_HOME/user-dirs.dirs"
conf=$XDG_CONFIG_HOME/kumite/kumite.conf
field() { grep -o " $2=[^ ]*" <<<"$1" | head -1 | cut -d= -f2; }  # field LINE NAME
run() {
  local name=$1
  shift
  timeout 300 "$kumite" --mute --size 960x540 --seed 1 "$@" >"$scratch/$name.out" 2>"$scratch/$name.err"  # --seed: a match, not the menu
}
report() { grep '^script ' "$scratch/$1.out" | sed -n "$2p"; }  # report NAME N

# --- Run 1, in real time: speed key 4 (0.35x), F11, F12, quit; the changes are saved.
printf 'frame 1 report\nframe 1 press 4\nframe 2 press F11\nframe 4 report\nframe 4 press F12\nframe 6 report\nframe 6 quit\n' \
  >"$scratch/first.txt"
run first --script "$scratch/first.txt" || fail "first run failed: $(cat "$scratch/first.err")"
r1=$(report first 1) r2=$(report first 2)
[[ $(field "$r1" fullscreen) == 0 && $(field "$r1" window) == 960x540 ]] || fail "run 1 did not start windowed at 960x540: $r1"
[[ $(field "$r2" fullscreen) == 1 && $(field "$r2" window) == 1280x1024 ]] || fail "F11 did not go fullscreen (1280x1024): $r2"
[[ $(field "$r2" speed) == 0.35 ]] || fail "key 4 did not set 0.35x: $r2"
shot=$(sed -n 's/^screenshot //p' "$scratch/first.out")
[[ $shot == "$HOME/Bilder/kumite-"[0-9][0-9][0-9][0-9]-[0-9][0-9]-[0-9][0-9]-[0-9][0-9][0-9][0-9][0-9][0-9].png ]] ||
  fail "F12 wrote '$shot', not a timestamped name in the pictures folder"
[[ -s $shot ]] && [[ $("$probe" "$shot" size) == "1280 1024" ]] || fail "the F12 screenshot is not a 1280x1024 PNG: $("$probe" "$shot" size 2>&1)"
grep -q '^speed = 0.35$' "$conf" || fail "the speed was not saved: $(cat "$conf" 2>&1)"
grep -q '^fullscreen = true$' "$conf" || fail "fullscreen was not saved: $(cat "$conf" 2>&1)"

# --- Run 2 reads them; F11 goes back to the window.
printf 'frame 1 report\nframe 1 press F11\nframe 2 report\nframe 2 quit\n' >"$scratch/second.txt"
run second --script "$scratch/second.txt" || fail "second run failed: $(cat "$scratch/second.err")"
r1=$(report second 1) r2=$(report second 2)
[[ $(field "$r1" speed) == 0.35 && $(field "$r1" fullscreen) == 1 ]] || fail "run 2 did not read the saved settings: $r1"
[[ $(field "$r2" fullscreen) == 0 && $(field "$r2" window) == 960x540 ]] || fail "F11 did not come back to the window: $r2"
grep -q '^fullscreen = false$' "$conf" || fail "leaving fullscreen was not saved"

# --- The command line overrides the file (and a one-off --speed is not saved).
printf 'frame 1 report\nframe 1 quit\n' >"$scratch/report.txt"
run third --speed 0.5 --fullscreen --script "$scratch/report.txt" || fail "third run failed: $(cat "$scratch/third.err")"
r1=$(report third 1)
[[ $(field "$r1" speed) == 0.50 && $(field "$r1" fullscreen) == 1 ]] || fail "the command line did not win: $r1"
grep -q '^speed = 0.35$' "$conf" || fail "a one-off --speed was saved"

# --- Key bindings from the file: Z steps forward, W does nothing.
printf '\n[keys]\nforward = Z\nback = W\n' >>"$conf"
printf 'frame 1 key Z down\nframe 2 report\nframe 2 key Z up\nframe 2 key S down\nframe 3 report\nframe 3 quit\n' >"$scratch/keys.txt"
run keys --frames 3 --fullscreen=false --script "$scratch/keys.txt" || fail "keys run failed: $(cat "$scratch/keys.err")"
[[ $(field "$(report keys 1)" rail) == 1 ]] || fail "the bound Z did not step forward: $(report keys 1)"
[[ $(field "$(report keys 2)" rail) == 0 ]] || fail "S still steps back after back = W: $(report keys 2)"
out=$("$kumite" --keys.quit Z --frames 0 2>&1); rc=$?
[[ $rc -eq 2 && $out == *"Z is bound to both forward and quit"* ]] || fail "a key bound twice was not refused: $rc $out"

# --- A broken settings file: exit 2 naming it.
printf 'speed = 9\n' >"$conf"
out=$("$kumite" --frames 0 2>&1); rc=$?
[[ $rc -eq 2 && $out == *"$conf: speed must be between 0.12 and 1.0"* ]] || fail "bad settings file: $rc $out"
rm "$conf"

# --- Fonts: without DejaVu Sans any font fontconfig has is used; with none the window refuses.
serif=/usr/share/fonts/truetype/dejavu/DejaVuSerif.ttf
if [[ -f $serif ]]; then
  mkdir -p "$scratch/fonts"
  cp "$serif" "$scratch/fonts/"
  printf '<?xml version="1.0"?>\n<fontconfig><dir>%s</dir><cachedir>%s</cachedir></fontconfig>\n' \
    "$scratch/fonts" "$scratch/fccache" >"$scratch/fonts.conf"
  FONTCONFIG_FILE=$scratch/fonts.conf run serif --frames 0 --screenshot "$scratch/serif.png" ||
    fail "a run with only DejaVu Serif failed: $(cat "$scratch/serif.err")"
  # The score "0" is drawn in white in the top-left panel: text is there.
  white=$("$probe" "$scratch/serif.png" near 255 255 255 40 0 0 240 80)
  [[ $white -ge 20 ]] || fail "no score text with DejaVu Serif ($white white pixels)"
fi
mkdir -p "$scratch/nofonts"
printf '<?xml version="1.0"?>\n<fontconfig><dir>%s</dir><cachedir>%s</cachedir></fontconfig>\n' \
  "$scratch/nofonts" "$scratch/fccache" >"$scratch/nofonts.conf"
FONTCONFIG_FILE=$scratch/nofonts.conf run nofont --frames 0
rc=$?
[[ $rc -eq 1 ]] && grep -q "no scalable font found" "$scratch/nofont.err" || fail "no fonts: exit $rc: $(cat "$scratch/nofont.err")"
FONTCONFIG_FILE=$scratch/nofonts.conf run nofont-nohud --frames 0 --no-hud || fail "--no-hud needs no font"

echo "$failures failure(s)"
[[ $failures -eq 0 ]]
