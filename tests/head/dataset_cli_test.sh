#!/usr/bin/env bash
# `anv1 dataset` end to end: bad usage exits 2 and writes nothing; a run writes count PNGs,
# labels.csv (count rows + header), a contact sheet and a JSON summary on stdout; a second run into
# the same folder, or into any folder that holds a file, is refused with exit 2; --threads does not
# change the output.
# Usage: dataset_cli_test.sh ANV1_BINARY WORK_DIR
set -u
anv1=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$anv1" dataset --help | grep -q -- "--margin" || fail "--help lacks --margin"

"$anv1" dataset --out "$work/bad" --count 0 2>"$work/err"; rc=$?
[ $rc -eq 2 ] || fail "--count 0 gave exit $rc, want 2"
[ "$(wc -l <"$work/err")" -eq 1 ] || fail "error is not one line: $(cat "$work/err")"
[ ! -e "$work/bad" ] || fail "bad usage wrote $work/bad"

# Every out-of-range value: exit 2, one line naming the value, nothing written; --help states the range
# the check enforces (the requirement in the error, "must be in ...").
for bad in "--count 0" "--image-size 4" "--margin 0.5" "--pairs 2" "--absent -1" "--sheet 401" "--threads -1"; do
  "$anv1" dataset --out "$work/bad" $bad 2>"$work/err"; rc=$?
  [ $rc -eq 2 ] || fail "$bad gave exit $rc, want 2"
  [ "$(wc -l <"$work/err")" -eq 1 ] || fail "$bad: error is not one line: $(cat "$work/err")"
  [ ! -e "$work/bad" ] || fail "$bad wrote $work/bad"
  grep -q "must be .*, got " "$work/err" || fail "$bad: error names no range: $(cat "$work/err")"
  # The user's flag, not the library's field (DatasetConfig.count), starts the message.
  grep -q "^anv1: error: ${bad%% *} must be " "$work/err" || fail "$bad: error does not name the flag: $(cat "$work/err")"
  requirement=$(sed -n 's/.* \(must be .*\), got .*/\1/p' "$work/err")
  flag=${bad%% *}
  [ "$flag" = "--threads" ] && continue  # the library's bound is on the resolved count; 0 = all cores
  "$anv1" dataset --help | grep -F -- "  $flag " | grep -qF -- "$requirement" ||
    fail "--help of $flag does not say '$requirement'"
done
"$anv1" dataset --out "$work/bad" --threads -1 2>"$work/err"
grep -qx -- "anv1: error: --threads must be >= 0, got -1" "$work/err" || fail "--threads -1: $(cat "$work/err")"

"$anv1" dataset --out "$work/a" --count 24 --image-size 32 --seed 3 --threads 1 >"$work/a.json" || fail "run a failed"
[ "$(ls "$work/a"/*.png | wc -l)" -eq 25 ] || fail "want 24 images + contact sheet"
[ "$(wc -l <"$work/a/labels.csv")" -eq 25 ] || fail "labels.csv rows"
head -1 "$work/a/labels.csv" | grep -q '^file,class_id,class_name,u,v,' || fail "labels.csv header"
grep -q '"class_counts"' "$work/a.json" || fail "no class balance on stdout"
[ "$(wc -l <"$work/a.json")" -eq 1 ] || fail "stdout is not one JSON line"
# --size is the old name of --image-size, kept hidden for one release.
"$anv1" dataset --out "$work/old" --count 2 --size 16 --sheet 0 >"$work/old.json" || fail "--size (alias) failed"
grep -q '"image_size":16' "$work/old.json" || fail "--size did not set the image size: $(cat "$work/old.json")"
"$anv1" dataset --help | grep -q -- "--size" && fail "--help lists the hidden alias --size"

"$anv1" dataset --out "$work/a" --count 24 --image-size 32 2>"$work/err2"; rc=$?
[ $rc -eq 2 ] || fail "second run into a dataset folder gave exit $rc, want 2"

# A folder with anything in it (here a user's PNG and no labels.csv) is refused too: nothing is replaced.
mkdir -p "$work/c"
echo "my picture" >"$work/c/000000.png"
"$anv1" dataset --out "$work/c" --count 24 --image-size 32 2>"$work/err3"; rc=$?
[ $rc -eq 2 ] || fail "a folder holding a user's file gave exit $rc, want 2"
grep -q "already exists; anv1 never overwrites" "$work/err3" || fail "non-empty folder: $(cat "$work/err3")"
[ "$(cat "$work/c/000000.png")" = "my picture" ] || fail "the user's PNG was overwritten"
[ "$(ls "$work/c" | wc -l)" -eq 1 ] || fail "files were added to the user's folder"

"$anv1" dataset --out "$work/b" --count 24 --image-size 32 --seed 3 --threads 2 >/dev/null || fail "run b failed"
cmp -s "$work/a/labels.csv" "$work/b/labels.csv" || fail "labels differ between 1 and 2 threads"
for f in "$work/a"/0*.png; do
  cmp -s "$f" "$work/b/$(basename "$f")" || fail "$(basename "$f") differs between 1 and 2 threads"
done
echo "dataset CLI: ok"
