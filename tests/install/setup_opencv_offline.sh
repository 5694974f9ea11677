#!/usr/bin/env bash
# tools/setup-opencv.sh with PyPI out of reach and an older recipe's build in the cache: one line on
# stderr naming the fallback, exit 0 (the set-up goes on with the system's OpenCV), nothing on stdout,
# and the old build unstamped, so that CMake does not take it for this recipe's.
#   setup_opencv_offline.sh <tools/setup-opencv.sh>
set -euo pipefail
script=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/cache/install"
echo "opencv-python 0.0 an older recipe" >"$tmp/cache/install/.anv1-recipe"
out=$(ANV1_OPENCV=auto ANV1_PYPI=http://127.0.0.1:9 ANV1_OPENCV_CACHE_DIR="$tmp/cache" bash "$script" 2>"$tmp/err")
fail() { echo "setup_opencv_offline: $1" >&2; cat "$tmp/err" >&2; exit 1; }
[ -z "$out" ] || fail "printed an install folder: $out"
[ "$(wc -l <"$tmp/err")" = 1 ] || fail "wrote other than one line on stderr"
grep -q "^setup-opencv: PyPI did not answer for opencv-python (http://127.0.0.1:9/pypi/opencv-python/json); anv1 builds against the system's OpenCV instead" "$tmp/err" \
  || fail "the line does not name the fallback"
[ ! -e "$tmp/cache/install/.anv1-recipe" ] || fail "the older recipe's stamp survived"
echo "setup_opencv_offline: ok: $(cat "$tmp/err")"
