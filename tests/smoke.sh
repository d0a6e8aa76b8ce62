#!/bin/sh
# Xvfb smoke test of the real app: it starts on an empty card, a box is dragged with xdotool,
# the screenshot is not blank, and the autosaved design on disk holds the box; a trembling ellipse
# drawn with the Freeform tool is accepted with hinges that hold (`foldlings check` warns of none). Then the
# 20-feature example is opened and animated (Space pressed repeatedly) and the frame time that
# FrameTimeDiagnosticsPlugin measured is printed.
#
# The app draws only on change (reactive): the idle app's CPU must be under 40 % of drawing every
# frame, at most 3 frames a second, and Space must wake it to animate the card.
#
# FOLDLINGS_BACKEND=vulkan|gl picks the graphics backend (default: automatic; Vulkan on
# lavapipe here) and the log must show that backend was used. SMOKE_NO_VULKAN=1 is a machine
# with OpenGL but no Vulkan driver (the Vulkan loader is pointed at a driver list that does not
# exist): the app's window must fall back to GL by itself, and `foldlings render` is then run with
# FOLDLINGS_BACKEND=gl on the machine's own drivers (GL forced although Vulkan is there).
# SMOKE_QUICK=1 skips the frame-time and idle parts (the GL run in scripts/test: the drawing,
# the render).
#
# Needs: xvfb-run, xdotool, ImageMagick (import, convert), xclip; a built binary:
#   cargo build && sh tests/smoke.sh [path/to/foldlings]
# Exit 0 on success; the screenshots stay in $OUT (default: a temporary folder).
set -eu
BIN=${1:-${CARGO_TARGET_DIR:-target}/debug/foldlings}
HERE=$(cd "$(dirname "$0")/.." && pwd)
OUT=${OUT:-$(mktemp -d)}
DATA=$(mktemp -d)
export FOLDLINGS_DATA_DIR="$DATA"
BACKEND=${FOLDLINGS_BACKEND:-}
if [ "${SMOKE_NO_VULKAN:-}" = 1 ]; then
  [ -z "$BACKEND" ] || { echo "smoke: SMOKE_NO_VULKAN=1 tests the automatic choice: unset FOLDLINGS_BACKEND" >&2; exit 1; }
  BACKEND=gl
  NO_VK="VK_ICD_FILENAMES=/nonexistent/smoke-icd.json VK_DRIVER_FILES=/nonexistent/smoke-icd.json"
else
  NO_VK=""
fi
printf '{"foldlings":1,"name":"smoke","card":{"width":148,"height":210},"features":[]}' > "$OUT/empty.json"
start=$(date +%s)

fail() { echo "smoke${BACKEND:+ ($BACKEND)}: FAIL: $*" >&2; exit 1; }

# The log names the backend the renderer runs on ("graphics: Vulkan on llvmpipe ...").
used_backend() {
  line=$(grep -m1 "graphics: " "$1" | sed 's/.*graphics: //') || fail "no graphics line in $1: $(tail -5 "$1")"
  case "$BACKEND" in
    vulkan) case "$line" in Vulkan*) ;; *) fail "expected Vulkan, the app drew with: $line" ;; esac ;;
    gl) case "$line" in Gl*) ;; *) fail "expected GL, the app drew with: $line" ;; esac ;;
  esac
  echo "smoke: $line"
}

xvfb-run -a -s "-screen 0 1280x800x24" sh -eu -c '
  env $2 "$0" "$1/empty.json" > "$1/app.log" 2>&1 &
  app=$!
  wid=$(xdotool search --sync --onlyvisible --name Foldlings | head -1)
  sleep 4
  xdotool windowfocus --sync "$wid" || true
  # The sketch is the left half below the toolbar; the card fits it. Drag a diagonal that
  # spans the middle fold: about (44,80)-(104,130) mm of the card.
  xdotool mousemove 230 300 mousedown 1
  for x in 260 290 320 350 380 410; do xdotool mousemove $x $((x + 40)); sleep 0.1; done
  xdotool mousemove 410 470; sleep 0.2; xdotool mouseup 1
  sleep 2
  import -window root "$1/smoke.png"
  # The Freeform tool (F): a trembling ellipse about 20 x 30 mm across the fold, right of the box
  # (centre near (120, 105) mm; the card is about 3.2 px a mm here), one pixel (0.3 mm) of tremor.
  xdotool key f; sleep 0.5
  awk "BEGIN { srand(14); for (i = 0; i <= 90; i++) { a = 6.283185 * i / 90;
    printf \"%d %d\\n\", 467 + 32 * cos(a) + int(rand() * 3) - 1, 410 + 48 * sin(a) + int(rand() * 3) - 1 } }" > "$1/ellipse.txt"
  first=1
  while read x y; do
    xdotool mousemove "$x" "$y"
    if [ $first = 1 ]; then sleep 0.1; xdotool mousedown 1; first=0; fi
    sleep 0.02
  done < "$1/ellipse.txt"
  sleep 0.1; xdotool mouseup 1
  sleep 4
  import -window root "$1/smoke-freeform.png"
  kill $app; wait $app || true
' "$BIN" "$OUT" "$NO_VK"

used_backend "$OUT/app.log"
grep -q '"box"' "$DATA/autosave.json" || fail "the autosave has no box: $(cat "$DATA/autosave.json" 2>/dev/null)"
colours=$(convert "$OUT/smoke.png" -format %k info:)
[ "$colours" -gt 50 ] || fail "screenshot looks blank ($colours colours)"
echo "smoke: box autosaved in $DATA/autosave.json; screenshot $OUT/smoke.png ($colours colours)"
grep -q '"freeform"' "$DATA/autosave.json" || fail "the trembling ellipse was not accepted: $(cat "$DATA/autosave.json")"
"$BIN" check "$DATA/autosave.json" > "$OUT/check.txt" 2>&1 || fail "the autosave does not fold: $(cat "$OUT/check.txt")"
if grep -q "may tear" "$OUT/check.txt"; then fail "the ellipse's hinges are short: $(grep "may tear" "$OUT/check.txt")"; fi
echo "smoke: a trembling freeform ellipse drawn with xdotool is accepted, its hinges 5 mm or more"

# `foldlings render` draws one frame with the real renderer and saves it.
xvfb-run -a -s "-screen 0 1280x800x24" env FOLDLINGS_BACKEND="$BACKEND" "$BIN" render "$HERE/assets/examples/city.json" --png "$OUT/render.png" --angle 70 --size 900x500 > "$OUT/render.log" 2>&1 \
  || fail "render failed: $(tail -3 "$OUT/render.log")"
size=$(convert "$OUT/render.png" -format %wx%h info:)
[ "$size" = 900x500 ] || fail "render is $size, not 900x500"
colours=$(convert "$OUT/render.png" -format %k info:)
[ "$colours" -gt 20 ] || fail "render looks blank ($colours colours)"
# The 3D view (right half) draws the card: a good part of it is not the background colour,
# and its planes are shaded in more than a few tones.
bg=$(convert "$OUT/render.png" -format '%[pixel:p{895,5}]' info:)
paper=$(convert "$OUT/render.png" -crop 450x500+450+0 +repage -fuzz 3% -fill black -opaque "$bg" -fill white +opaque black -format '%[fx:mean]' info:)
tones=$(convert "$OUT/render.png" -crop 450x500+450+0 +repage -format %k info:)
awk -v p="$paper" 'BEGIN { exit !(p > 0.08) }' || fail "the 3D view is (nearly) empty: $paper of it is not the background $bg"
[ "$tones" -gt 12 ] || fail "the 3D view has only $tones colours: no shaded planes"
echo "smoke: render wrote $OUT/render.png ($size, $colours colours; 3D view: $paper not background, $tones colours)"
used_backend "$OUT/render.log"
if [ "${SMOKE_NO_VULKAN:-}" = 1 ]; then
  # No driver at all (Vulkan's and EGL's loaders find none): the kiosk shows the paragraph on its
  # screen, drawn with the X server's own font, until a key is pressed; then it exits with status 2.
  xvfb-run -a -s "-screen 0 1280x800x24" sh -u -c '
    VK_ICD_FILENAMES=/nonexistent/smoke-icd.json VK_DRIVER_FILES=/nonexistent/smoke-icd.json \
      __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/smoke-egl.json "$0" --kiosk --export-dir "$1/kiosk" > "$1/nogpu.log" 2>&1 &
    app=$!
    for i in $(seq 1 50); do xdotool search --name "Foldlings: no graphics" > /dev/null 2>&1 && break; sleep 0.2; done
    sleep 1
    import -window root "$1/nogpu.png"
    kill -0 $app 2> /dev/null && echo running > "$1/nogpu.shown"
    xdotool key Escape
    for i in $(seq 1 50); do kill -0 $app 2> /dev/null || break; sleep 0.1; done
    kill $app 2> /dev/null
    wait $app; echo $? > "$1/nogpu.status"
  ' "$BIN" "$OUT"
  [ -f "$OUT/nogpu.shown" ] || fail "the kiosk without graphics did not stay on screen: $(cat "$OUT/nogpu.log")"
  [ "$(cat "$OUT/nogpu.status")" = 2 ] || fail "the kiosk without graphics exited with $(cat "$OUT/nogpu.status") after a key, not 2: $(cat "$OUT/nogpu.log")"
  grep -q "The kiosk shows this on its screen too" "$OUT/nogpu.log" || fail "the kiosk's paragraph does not say it is on screen: $(cat "$OUT/nogpu.log")"
  bg=$(convert "$OUT/nogpu.png" -format '%[pixel:p{3,3}]' info:)
  text=$(convert "$OUT/nogpu.png" -colorspace gray -threshold 50% -format '%[fx:mean]' info:)
  awk -v t="$text" 'BEGIN { exit !(t > 0.01 && t < 0.3) }' || fail "the kiosk's screen shows no text: $text of it is light (background $bg)"
  echo "smoke: the kiosk without graphics shows the paragraph on screen ($text of it light text on $bg), exits 2 after a key"
fi
if [ "${SMOKE_QUICK:-}" = 1 ]; then
  echo "smoke${BACKEND:+ ($BACKEND)}: ok in $(($(date +%s) - start)) s (quick)"
  exit 0
fi

# Idle: the design open, nothing moving, no input for 8 s. Drawing only on change, the app wakes
# once a second (lib.rs IDLE_WAIT); drawing every frame (FOLDLINGS_REDRAW=continuous) it keeps a
# core busy. CPU seconds from /proc (utime + stime, in clock ticks); frames from the app's redraw
# log (FOLDLINGS_REDRAW_LOG=1: a line a second with the frames drawn and what asked for them).
# Then Space on the idle app: the card must animate at once, frame after frame.
xvfb-run -a -s "-screen 0 1280x800x24" sh -eu -c '
  cpu() { awk -v t="$(getconf CLK_TCK)" "{ printf \"%.2f\", (\$14 + \$15) / t }" "/proc/$1/stat"; }
  lines() { grep -c "redraw log: " "$1" || true; }
  for mode in reactive continuous; do
    log="$1/idle-$mode.log"
    FOLDLINGS_REDRAW_LOG=1 FOLDLINGS_REDRAW=$mode "$0" "$2/assets/examples/towers.json" > "$log" 2>&1 &
    app=$!
    wid=$(xdotool search --sync --onlyvisible --name Foldlings | head -1)
    sleep 4
    a=$(cpu $app); l1=$(lines "$log"); sleep 8; b=$(cpu $app); l2=$(lines "$log")
    echo "$mode $a $b $l1 $l2" >> "$1/idle.txt"
    if [ $mode = reactive ]; then
      xdotool windowfocus --sync "$wid" || true
      xdotool key space
      # 6 s, not 3: under Xvfb and lavapipe the frames of the window sometimes stop for about 1.9 s
      # and then go on (seen in 6 of 15 runs, before and after partial frames, with and without
      # vsync; BENCHMARKS.md), and the log line with the frames of the opening came after 3 s.
      sleep 6
    fi
    kill $app; wait $app || true
  done
' "$BIN" "$OUT" "$HERE"
idle=$(awk '$1 == "reactive" { print $3 - $2 }' "$OUT/idle.txt")
busy=$(awk '$1 == "continuous" { print $3 - $2 }' "$OUT/idle.txt")
# Frames a second in the 8 s (the log's lines that ended in them), in each mode.
fps() {
  set -- $(awk -v m="$1" '$1 == m { print $4, $5 }' "$OUT/idle.txt") "$OUT/idle-$1.log"
  grep "redraw log: " "$3" | sed -n "$(($1 + 1)),$2p" \
    | sed 's/.*redraw log: \([0-9]*\) frames in \([0-9.]*\) s.*/\1 \2/' \
    | awk '{ f += $1; t += $2 } END { if (t > 0) printf "%.1f", f / t; else print "none" }'
}
idle_fps=$(fps reactive)
busy_fps=$(fps continuous)
echo "smoke: idle for 8 s: $idle CPU-s and $idle_fps frames/s drawing on change; $busy CPU-s and $busy_fps frames/s drawing every frame"
[ "$idle_fps" != none ] || fail "no redraw log from the idle app: $(tail -3 "$OUT/idle-reactive.log")"
# Robust on a loaded machine: the idle app wakes once a second, the busy one draws all it can.
awk -v i="$idle" -v b="$busy" 'BEGIN { exit !(i < 0.4 * b) }' \
  || fail "the idle app is not idle: $idle CPU-s in 8 s, not under 40 % of drawing every frame ($busy); what asked for frames: $(grep "redraw log: " "$OUT/idle-reactive.log" | tail -1 | sed 's/.*redraw log: //')"
awk -v f="$idle_fps" 'BEGIN { exit !(f <= 3) }' \
  || fail "the idle app drew $idle_fps frames a second (at most 3: it wakes once a second); $(grep "redraw log: " "$OUT/idle-reactive.log" | tail -1 | sed 's/.*redraw log: //')"
# Space on the idle app: a second of the log with the card animating and several frames in it.
anim=$(grep "redraw log: " "$OUT/idle-reactive.log" | sed -n "$(awk '$1 == "reactive" { print $5 + 1 }' "$OUT/idle.txt"),\$p" \
  | grep "busy: animating" | sed 's/.*redraw log: \([0-9]*\) frames.*/\1/' | sort -n | tail -1)
[ "${anim:-0}" -ge 4 ] || fail "Space on the idle app did not animate the card frame after frame (best second: ${anim:-no} frames while animating): $(grep "redraw log: " "$OUT/idle-reactive.log" | tail -3 | sed 's/.*redraw log: //')"
echo "smoke: Space on the idle app animates at once ($anim frames in its busiest second)"

# Partial frames (crates/app/src/partial.rs) draw what whole frames draw: the towers example,
# every frame drawn, closed with Space (the toolbar's label and angle change), turned by a drag
# in the 3D view (the card moves, egui does not change), then still while the pointer moves over
# toolbar buttons and over the guide's button above the 3D view (egui changes outside the card:
# partial frames with the card left as it is, the preview camera off); a screenshot. The same
# again with every frame whole (FOLDLINGS_PARTIAL=0). The two may differ only in the status bar
# (its frame time). A build that left the card as it was after the drag failed here, and so did
# one that missed new glyphs in egui's font atlas (the toolbar read "en" for "Open").
for partial in 1 0; do
  xvfb-run -a -s "-screen 0 1280x800x24" sh -eu -c '
    FOLDLINGS_PARTIAL=$3 FOLDLINGS_REDRAW=continuous FOLDLINGS_FRAME_LOG=1 "$0" "$2/assets/examples/towers.json" > "$1/partial-$3.log" 2>&1 &
    app=$!
    wid=$(xdotool search --sync --onlyvisible --name Foldlings | head -1)
    sleep 5
    xdotool windowfocus --sync "$wid" || true
    xdotool mousemove 900 400; sleep 0.3; xdotool key space; sleep 3
    # The 3D view turned by a drag in it (the card moves on screen, egui does not change).
    xdotool mousemove 900 620 mousedown 1
    for x in 920 940 960 980 1000; do xdotool mousemove $x 600; sleep 0.1; done
    xdotool mouseup 1; sleep 1
    xdotool mousemove 60 20; sleep 1.5; xdotool mousemove 140 20; sleep 1.5
    xdotool mousemove 982 277; sleep 2
    import -window root "$1/partial-$3.png"
    kill $app; wait $app || true
  ' "$BIN" "$OUT" "$HERE" "$partial"
done
still=$(grep "frames drawn whole" "$OUT/partial-1.log" | tail -1 | sed -n "s/.*(\([0-9]*\) with the card still).*/\1/p")
[ "${still:-0}" -gt 10 ] || fail "no partial frames with the card still: $(grep "frames drawn whole" "$OUT/partial-1.log" | tail -1)"
convert "$OUT/partial-1.png" -crop 640x400+640+200 +repage -unique-colors txt: | tail -n +2 | wc -l > "$OUT/partial-colours.txt"
[ "$(cat "$OUT/partial-colours.txt")" -gt 8 ] || fail "the 3D view of the partial frames shows no card ($(cat "$OUT/partial-colours.txt") colours)"
diff_box=$(convert "$OUT/partial-1.png" "$OUT/partial-0.png" -compose difference -composite -threshold 0 -format "%@" info:)
case "$diff_box" in
  # %@ of an image with no difference: ImageMagick gives its whole size or a 0x0 box.
  0x0+*|1280x800+0+0) ;;
  *) y=$(echo "$diff_box" | sed 's/^[0-9]*x[0-9]*+[0-9]*+\([0-9]*\)$/\1/')
     [ "$y" -ge 772 ] || fail "partial and whole frames differ outside the status bar, in $diff_box (screenshots $OUT/partial-1.png, $OUT/partial-0.png)" ;;
esac
echo "smoke: partial frames ($still with the card still) draw what whole frames draw (differing only in $diff_box, the status bar)"

# Export > Share on the desktop copies the card as a link to the clipboard (issue 16): the
# towers example open, the Export menu and its Share item clicked (where the browser test clicks
# them at 1280x800), the clipboard read with xclip while the app still holds it. The link must
# hold the whole design: its #d= part is the design compact JSON, raw DEFLATE, base64url.
xvfb-run -a -s "-screen 0 1280x800x24" sh -eu -c '
  "$0" "$2/assets/examples/towers.json" > "$1/share.log" 2>&1 &
  app=$!
  wid=$(xdotool search --sync --onlyvisible --name Foldlings | head -1)
  sleep 5
  xdotool windowfocus --sync "$wid" || true
  xdotool mousemove 1020 18 click 1
  sleep 2
  # Onto the item first, then the click, as a hand does (kiosk_smoke.sh likewise): idle, the
  # app draws on input only, and a move and a click in one frame were not always a click on
  # the item of the menu (seen on a fresh machine, in two runs of two).
  xdotool mousemove 1050 259; sleep 1; xdotool click 1
  for i in $(seq 1 20); do
    xclip -o -selection clipboard > "$1/share.txt" 2> /dev/null && [ -s "$1/share.txt" ] && break
    sleep 0.5
  done
  import -window root "$1/share.png"
  kill $app; wait $app || true
' "$BIN" "$OUT" "$HERE"
python3 - "$OUT/share.txt" "$HERE/assets/examples/towers.json" <<'PY' || fail "Export > Share did not copy the card as a link: $(head -c 200 "$OUT/share.txt" 2>/dev/null) $(grep -i link "$OUT/share.log" | tail -2)"
import base64, json, sys, zlib
link = open(sys.argv[1]).read().strip()
assert link.startswith("https://") and "#d=" in link, link[:80]
payload = link.split("#d=", 1)[1].split("&")[0]
design = json.loads(zlib.decompress(base64.urlsafe_b64decode(payload + "=" * (-len(payload) % 4)), -15))
want = json.load(open(sys.argv[2]))
assert len(design["features"]) == len(want["features"]), (len(design["features"]), len(want["features"]))
assert design["card"] == want["card"], (design["card"], want["card"])
print(f"smoke: Export > Share copied a link of {len(link)} characters holding the card ({len(design['features'])} features)")
PY

# Frame time with a 20-feature design animating (Space every 0.7 s for ~20 s), every frame drawn.
xvfb-run -a -s "-screen 0 1280x800x24" sh -eu -c '
  FOLDLINGS_REDRAW=continuous "$0" "$2/assets/examples/towers.json" > "$1/towers.log" 2>&1 &
  app=$!
  wid=$(xdotool search --sync --onlyvisible --name Foldlings | head -1)
  sleep 3
  xdotool windowfocus --sync "$wid" || true
  for i in $(seq 1 30); do xdotool key space; sleep 0.7; done
  import -window root "$1/towers.png"
  kill $app; wait $app || true
' "$BIN" "$OUT" "$HERE"
grep "frame time" "$OUT/towers.log" | sed 's/.*frame time/frame time/' | tail -3
echo "smoke${BACKEND:+ ($BACKEND)}: ok in $(($(date +%s) - start)) s"
