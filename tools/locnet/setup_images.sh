#!/usr/bin/env bash
# Fills the photograph folders of LocNet's real-image work from Debian's packages, with their licences:
#   <dir>/train/           photo scenes of the training set (anv1 dataset --scene photo|mixed --images <dir>/train):
#                          tuxpaint-data's photo templates (bark, rocks, cliffs, trees, sea, sheep...) and
#                          gimp-data's patterns (wood, stone, fabric, paper, water...; GIMP .pat -> PNG)
#   <dir>/test/backdrops/  the real-photograph test set's textured backdrops (make_photo_set.py): mate-backgrounds'
#                          nature photos and lomiri-wallpapers-20.04's photos
#   <dir>/test/objects/    its objects: tuxpaint-stamps-default's photographed things cut out with alpha
#                          (fruit, vegetables, balls, household things, clothes, flowers; no cartoon folders)
#   <dir>/licences/        each package's copyright file; <dir>/MANIFEST.tsv: package, version, split, file, sha256
# Training draws only train/; the test set only test/: no package feeds both. The packages are downloaded
# (apt-get download) and unpacked here, not installed. Idempotent: a filled <dir> (its MANIFEST.tsv) is kept.
# Usage: tools/locnet/setup_images.sh [DIR]     (default .cache/locnet-images in the repository)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
dir=${1:-$root/.cache/locnet-images}
if [ -s "$dir/MANIFEST.tsv" ]; then echo "$dir"; exit 0; fi
work=$(mktemp -d)
chmod 755 "$work"  # apt-get download fetches as the _apt user
trap 'rm -rf "$work"' EXIT
pkgs=(tuxpaint-data gimp-data mate-backgrounds lomiri-wallpapers-20.04 tuxpaint-stamps-default)
( cd "$work" && apt-get download "${pkgs[@]}" >/dev/null ) || {
  echo "setup_images: apt-get download ${pkgs[*]} failed (apt-get update first?)" >&2; exit 1; }
rm -rf "$dir.tmp" && mkdir -p "$dir.tmp"/{train,test/backdrops,test/objects,licences}
for p in "${pkgs[@]}"; do
  mkdir -p "$work/x/$p"
  dpkg-deb -x "$work/${p}"_*.deb "$work/x/$p"
  cp "$work/x/$p/usr/share/doc/$p/copyright" "$dir.tmp/licences/$p.copyright"
done
cp "$work"/x/tuxpaint-data/usr/share/tuxpaint/templates/*.jpg "$dir.tmp/train/"
/usr/bin/python3 "$root/tools/locnet/gimp_pattern.py" "$work/x/gimp-data/usr/share/gimp/2.0/patterns" "$dir.tmp/train"
cp "$work"/x/mate-backgrounds/usr/share/backgrounds/mate/nature/*.jpg "$dir.tmp/test/backdrops/"
cp "$work"/x/lomiri-wallpapers-20.04/usr/share/backgrounds/*.jpg "$dir.tmp/test/backdrops/"
stamps="$work/x/tuxpaint-stamps-default/usr/share/tuxpaint/stamps"
for sub in food/fruit food/vegetables sports household household/tools clothes plants/flowers; do
  for f in "$stamps/$sub"/*.png; do
    [ -f "$f" ] && cp "$f" "$dir.tmp/test/objects/$(echo "$sub" | tr / _)_$(basename "$f")"
  done
done
{
  printf 'package\tversion\tsplit\tfile\tsha256\n'
  for p in "${pkgs[@]}"; do
    v=$(dpkg-deb -f "$work/${p}"_*.deb Version)
    case $p in tuxpaint-data|gimp-data) split=train ;; *) split=test ;; esac
    echo "$p $v $split"
  done > "$work/versions"
  ( cd "$dir.tmp" && find train test -type f | LC_ALL=C sort ) | while read -r f; do
    case $f in
      train/*.jpg) p=tuxpaint-data ;; train/*) p=gimp-data ;;
      test/backdrops/*) if [ -f "$work/x/mate-backgrounds/usr/share/backgrounds/mate/nature/$(basename "$f")" ]; then
                          p=mate-backgrounds; else p=lomiri-wallpapers-20.04; fi ;;
      *) p=tuxpaint-stamps-default ;;
    esac
    read -r _ v split < <(grep "^$p " "$work/versions")
    printf '%s\t%s\t%s\t%s\t%s\n' "$p" "$v" "$split" "$f" "$(sha256sum "$dir.tmp/$f" | cut -d' ' -f1)"
  done
} > "$dir.tmp/MANIFEST.tsv"
rm -rf "$dir" && mv "$dir.tmp" "$dir"
echo "$dir"
