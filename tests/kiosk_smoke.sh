#!/bin/sh
# Xvfb smoke test of kiosk mode with the real app: it fills the screen, a tap starts a card, a
# box is drawn and "Make my card" writes ticket 001 (design and cutter file); Escape, Ctrl+Q,
# Alt+F4 and Ctrl+W do not quit it; the operator's Ctrl+Alt+Shift+O and "Quit the kiosk" do.
#
# Needs: xvfb-run, xdotool, ImageMagick; a built binary:
#   cargo build && sh tests/kiosk_smoke.sh [path/to/foldlings]
set -eu
BIN=${1:-${CARGO_TARGET_DIR:-target}/debug/foldlings}
OUT=${OUT:-$(mktemp -d)}
export FOLDLINGS_DATA_DIR="$OUT/data" Q="$OUT/queue"
fail() { echo "kiosk smoke: FAIL: $*" >&2; exit 1; }

xvfb-run -a -s "-screen 0 1280x800x24" sh -eu -c '
  "$0" --kiosk --export-dir "$Q" --idle-minutes 5 > "$1/kiosk.log" 2>&1 &
  app=$!
  sleep 12
  import -window root "$1/attract.png"
  xdotool mousemove 640 400 click 1; sleep 3
  # A box across the fold: (44,75)-(104,130) mm of the card in the left half.
  xdotool mousemove 231 321 mousedown 1
  for p in "260 350" "300 390" "340 430" "380 470" "408 483"; do xdotool mousemove $p; sleep 0.3; done
  xdotool mouseup 1; sleep 3
  # Buttons as a hand presses them: the pointer there first, then the press (a move, press and
  # release in one burst on the sleeping app once lost the Quit click, see the note on issue 17).
  xdotool mousemove 1068 34; sleep 0.5; xdotool click 1; sleep 3
  import -window root "$1/ticket.png"
  for k in Escape ctrl+q alt+F4 ctrl+w; do xdotool key $k; sleep 1; done
  kill -0 $app || { echo "quit by a visitor key" > "$1/verdict"; exit 0; }
  xdotool key ctrl+alt+shift+o; sleep 3
  import -window root "$1/operator.png"
  xdotool mousemove 1164 66; sleep 0.5; xdotool click 1
  for i in $(seq 1 20); do kill -0 $app 2>/dev/null || break; sleep 1; done
  if kill -0 $app 2>/dev/null; then echo "Quit did not quit" > "$1/verdict"; kill $app; else wait $app && echo ok > "$1/verdict" || echo "exit code $?" > "$1/verdict"; fi
' "$BIN" "$OUT"

[ "$(cat "$OUT/verdict")" = ok ] || fail "$(cat "$OUT/verdict") (log: $OUT/kiosk.log)"
[ "$(convert "$OUT/attract.png" -format %wx%h info:)" = 1280x800 ] || fail "no screenshot"
# The window fills the screen: the attract band reaches the bottom-right corner.
corner=$(convert "$OUT/attract.png" -format '%[pixel:p{1270,790}]' info:)
[ "$corner" != "srgb(0,0,0)" ] || fail "the kiosk does not fill the screen (black corner)"
ls "$Q"/001-card.json "$Q"/001-card.print.svg > /dev/null || fail "no ticket 001 in $Q: $(ls -A "$Q")"
grep -q '"box"' "$Q/001-card.json" || fail "ticket 001 holds no box"
echo "kiosk smoke: ok (screens in $OUT)"
