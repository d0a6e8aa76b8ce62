#!/bin/sh
# The browser build in headless Chromium (tests/web.mjs): the wasm is at most 5 MiB gzipped, the
# first picture's time and the frame times are measured, the page draws the card, a mouse drag
# adds a box autosaved in localStorage (kept over a reload), the app opens and draws with the
# network off after one visit (service worker) and a new build replaces the cached one, and on
# a 390×844 portrait phone page a finger drag adds a box and a pinch turns the 3D card; a design
# link opens as a new gallery entry (a damaged one says why), Export › Share downloads or shares
# the PNG and SVG (the Web Share API stubbed both ways) and Export › GIF downloads the opening.
#   scripts/web-build && sh tests/web.sh [dist]
# Installs Debian's chromium if it is missing and playwright-core from npm into
# ~/.cache/foldlings/playwright (no browser download: it drives /usr/bin/chromium).
# Screenshots and the console log stay in $OUT (default: a temporary folder).
set -eu
HERE=$(cd "$(dirname "$0")/.." && pwd)
DIST=$(cd "${1:-$HERE/dist}" && pwd)
OUT=${OUT:-$(mktemp -d)}
PW_DIR=${PW_DIR:-$HOME/.cache/foldlings/playwright}
[ -f "$DIST/index.html" ] && [ -f "$DIST/build.json" ] && [ -f "$DIST/sw.js" ] || { echo "web: no build in $DIST: run scripts/web-build first" >&2; exit 2; }

PW_DIR="$PW_DIR" sh "$HERE/scripts/browser-setup"

# The site is a copy of dist/: the test publishes a new build's service worker there (the update
# replaces the cache) without touching dist/.
SITE="$OUT/site"
rm -rf "$SITE"
cp -r "$DIST" "$SITE"

# A free port on the loopback, and a static server for the copy.
PORT=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
python3 -m http.server --bind 127.0.0.1 --directory "$SITE" "$PORT" > "$OUT/server.log" 2>&1 &
server=$!
trap 'kill $server 2>/dev/null || true' EXIT INT TERM
i=0
until python3 -c "import urllib.request as u; u.urlopen('http://127.0.0.1:$PORT/index.html', timeout=2)" 2>/dev/null; do
    i=$((i + 1))
    [ $i -lt 50 ] || { echo "web: FAIL: the server did not start: $(cat "$OUT/server.log")" >&2; exit 1; }
    sleep 0.2
done

URL="http://127.0.0.1:$PORT/" SITE="$SITE" OUT="$OUT" PW_DIR="$PW_DIR" CHROMIUM="$(command -v chromium)" node "$HERE/tests/web.mjs"
