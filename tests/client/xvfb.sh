# Sourced by the window tests: start_xvfb SCRATCH starts a private Xvfb server (1280x1024)
# that picks a free display number, waits until it accepts clients, exports DISPLAY and sets
# xvfb_pid (the caller's EXIT trap kills it). Returns 77 when Xvfb is not installed.
start_xvfb() {
  local scratch=$1
  command -v Xvfb >/dev/null || { echo "SKIP: Xvfb is not installed (Debian: xvfb)"; return 77; }
  # -noreset: the server would reset when its last client leaves, and a window opened right
  # after a short-lived connection (the display check) could find it resetting.
  Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp -noreset 3>"$scratch/display" 2>"$scratch/xvfb.err" &
  xvfb_pid=$!
  for _ in $(seq 100); do
    [[ -s $scratch/display ]] && break
    sleep 0.1
  done
  [[ -s $scratch/display ]] || { echo "FAIL: Xvfb did not start: $(cat "$scratch/xvfb.err")"; return 1; }
  export DISPLAY=":$(head -1 "$scratch/display")"
}
