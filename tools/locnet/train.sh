#!/usr/bin/env bash
# Reproduces the shipped LocNet: fetches the photographs (tools/locnet/setup_images.sh), renders 24000
# training/validation images (seed 101, --scene mixed: 30% plain rooms, 35% textured rooms of the training
# split, 35% photo scenes of the training photographs), 2000 fresh images of the training split for the
# "none" prior shift (seed 9100: half textured, half photo scenes), 2000 fresh plain test images (seed 9001)
# and 2000 fresh textured test images of the held-out split (seed 9002) with `anv1 dataset`, trains 24 epochs
# on 1 thread, writes models/locnet.onnx + models/locnet.json, re-records the C++ test's onnxruntime
# reference (tests/data/locnet) and the card's robustness table (tools/locnet/stress_eval.py), then composes
# the real-photograph test sets (make_photo_set.py, seeds 9311 plain walls and 9312 textured backdrops,
# from packages training never draws) and records their scores in the card. About 45 minutes on this
# 2-core machine.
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
images=$(bash tools/locnet/setup_images.sh)
"$py" tools/locnet/train.py --anv1 "$anv1" --out models --count 24000 --epochs 24 --calibrate-seed 9100 \
  --textured 0.35 --photo 0.35 --images "$images/train" "$@"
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
# The real-photograph test sets, scored through the C++ path (anv1 locnet eval) and recorded in the card.
photos=$(mktemp -d)
for set in "plain 9311" "textured 9312"; do
  read -r backdrop seed <<<"$set"
  /usr/bin/python3 tools/locnet/make_photo_set.py --images "$images" --out "$photos/$backdrop" --backdrop "$backdrop" \
    --seed "$seed" --count 2000 >/dev/null
  "$anv1" locnet eval "$photos/$backdrop" --png "$photos/$backdrop.png" 2>/dev/null > "$photos/$backdrop.json"
  /usr/bin/python3 tools/locnet/record_photo_eval.py models/locnet.json "$backdrop" "$seed" "$photos/$backdrop.json"
done
rm -rf "$photos"
