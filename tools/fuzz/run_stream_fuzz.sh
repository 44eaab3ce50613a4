#!/usr/bin/env bash
# The match stream decoder's libFuzzer target alone (run_fuzz.sh builds and runs every target;
# this runs its `stream` one).
# Usage: run_stream_fuzz.sh SOURCE_DIR BUILD_DIR RUNS
set -euo pipefail
exec bash "$(dirname "$0")/run_fuzz.sh" "$1" "$2" "$3" stream
