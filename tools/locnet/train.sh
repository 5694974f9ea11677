#!/usr/bin/env bash
# Reproduces the shipped LocNet: renders 24000 training/validation images (seed 101, --scene mixed: half
# plain, half textured rooms of the training split), 2000 fresh textured images of the training split for
# the "none" prior shift (seed 9100), 2000 fresh plain test images (seed 9001) and 2000 fresh textured test
# images of the held-out split (seed 9002) with `anv1 dataset`, trains 24 epochs on 1 thread, writes
# models/locnet.onnx + models/locnet.json, then re-records the C++ test's onnxruntime reference
# (tests/data/locnet) and the card's robustness table (tools/locnet/stress_eval.py). About 30 minutes on this 2-core machine with another job on the other core.
# Usage: tools/locnet/train.sh [BUILD_DIR] [extra train.py args]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
shift || true
anv1="$build/apps/anv1/anv1"
[ -x "$anv1" ] || { echo "train.sh: $anv1 not built (ninja -C $build anv1_cli)" >&2; exit 2; }
py="$root/.venv/bin/python"   # Debian's python3 + onnxruntime (tools/setup-python.sh)
[ -x "$py" ] || py=/usr/bin/python3
cd "$root"
"$py" tools/locnet/train.py --anv1 "$anv1" --out models --count 24000 --epochs 24 --calibrate-seed 9100 "$@"
if "$py" -c "import onnxruntime" 2>/dev/null; then
  # Reference inputs: a few fresh renders (seed 4242, never used for training) for the C++ test.
  ref_imgs=$(mktemp -d)
  "$anv1" dataset --out "$ref_imgs/d" --count 40 --image-size 64 --seed 4242 --sheet 0 >/dev/null
  "$py" tools/locnet/record_reference.py --images "$ref_imgs/d"
  rm -rf "$ref_imgs"
  /usr/bin/python3 tools/locnet/make_test_models.py
  # The card's robustness table: the first 600 images of the held-out textured test set (seed 9002).
  stress_imgs=$(mktemp -d)
  "$anv1" dataset --out "$stress_imgs/d" --count 600 --image-size 64 --seed 9002 --scene textured --split test \
    --sheet 0 >/dev/null
  "$py" tools/locnet/stress_eval.py "$stress_imgs/d" --record robustness_textured >/dev/null
  rm -rf "$stress_imgs"
fi
