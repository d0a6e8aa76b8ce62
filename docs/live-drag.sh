#!/bin/sh
# Makes docs/live-drag.png: the real app under Xvfb, a box's top fold dragged live with xdotool (screenshots before, mid-drag, where it cannot fold, after release). Usage: sh docs/live-drag.sh BINARY OUT_DIR, then the montage line below.
set -eu
BIN=$1; OUT=$2
DATA=$(mktemp -d); export FOLDLINGS_DATA_DIR="$DATA"
printf '{"foldlings":1,"name":"live drag","card":{"width":148,"height":210},"features":[{"kind":"box","from":[34,60],"to":[114,150]},{"kind":"box","from":[54,85],"to":[94,115]}]}' > "$OUT/design.json"
xvfb-run -a -s "-screen 0 1280x800x24" sh -eu -c '
  "$0" "$1/design.json" > "$1/app.log" 2>&1 &
  app=$!
  wid=$(xdotool search --sync --onlyvisible --name Foldlings | head -1)
  sleep 5
  xdotool windowfocus --sync "$wid" || true
  xdotool mousemove 982 277 click 1; sleep 1
  xdotool key s; sleep 0.5
  xdotool mousemove 320 313 click 1; sleep 1
  xdotool mousemove 320 265; sleep 0.3; xdotool mousedown 1; sleep 0.3
  n=0
  for ymm in 61 63 65 67 69 71 73 75; do
    y=$(awk -v m=$ymm "BEGIN { printf \"%d\", 72 + 3.21 * m }")
    xdotool mousemove 320 $y; sleep 0.6
    n=$((n + 1))
    case $n in 2|5|8) import -window root "$1/drag$n.png" ;; esac
  done
  # Past what folds: the box would leave its parent; the feature stays at the last that folds.
  for ymm in 90 100; do
    y=$(awk -v m=$ymm "BEGIN { printf \"%d\", 72 + 3.21 * m }")
    xdotool mousemove 320 $y; sleep 0.8
  done
  import -window root "$1/drag-refused.png"
  y=$(awk "BEGIN { printf \"%d\", 72 + 3.21 * 75 }")
  xdotool mousemove 320 $y; sleep 0.8
  xdotool mouseup 1; sleep 1.5
  import -window root "$1/drag-done.png"
  kill $app; wait $app || true
' "$BIN" "$OUT"
cat "$DATA/autosave.json" | tr -d ' \n' | head -c 400; echo
# The picture in docs/: four screens at half size, 2 x 2.
cd "$OUT" && for f in step0 drag5 drag-refused drag-done; do convert $f.png -crop 1280x772+0+0 -resize 50% s-$f.png; done
montage s-step0.png s-drag5.png s-drag-refused.png s-drag-done.png -tile 2x2 -geometry +4+4 -background '#202024' live-drag.png
