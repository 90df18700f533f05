#!/bin/sh
# The X server of the interposer tests (a CTest fixture):
#   xvfb.sh start STATE   starts Xvfb on a free display, writes STATE.display and STATE.pid
#   xvfb.sh stop STATE    stops it
set -eu
state=$2
case $1 in
start)
  rm -f "$state.display" "$state.pid"
  # Every descriptor redirected, or CTest waits for the server to exit.
  setsid Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp -noreset \
    </dev/null >/dev/null 2>"$state.log" 3>"$state.display" &
  echo $! >"$state.pid"
  for _ in $(seq 100); do
    [ -s "$state.display" ] && exit 0
    sleep 0.1
  done
  echo "xvfb.sh: Xvfb did not start; its log:" >&2
  cat "$state.log" >&2
  exit 1
  ;;
stop)
  [ -f "$state.pid" ] && kill "$(cat "$state.pid")" 2>/dev/null || true
  rm -f "$state.display" "$state.pid"
  ;;
esac
