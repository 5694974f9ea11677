#!/usr/bin/env bash
# Builds a newer OpenCV than Debian 12's 4.6 into .cache/opencv/install, where CMake picks it up
# (ANV1_OPENCV=auto, the default): OpenCV 4.12's DNN module runs LocNet about 1.7x faster than 4.6's
# (docs/benchmarks.md). The source is the source distribution PyPI serves for opencv-python (its opencv/
# folder is OpenCV itself, Apache-2.0), checked against the sha256 below. Only the modules anv1 links are
# built: core, imgproc, imgcodecs (the system's libpng, libjpeg, libwebp and zlib; BMP and PPM), videoio
# (its own MJPEG writer) and dnn (its bundled protobuf); nothing is downloaded at build time (IPP off).
#
# Idempotent: a finished build leaves a stamp naming its recipe, and a later run with the same recipe does
# nothing. About 10 minutes on 2 cores. When the download or the build fails, the script says so on stderr
# and exits 0, and CMake falls back to the system's OpenCV (Debian's 4.6). ANV1_OPENCV=system skips it.
#   tools/setup-opencv.sh        prints the install folder when it is ready
# ANV1_PYPI (default https://pypi.org) names a PyPI mirror; ANV1_OPENCV_CACHE_DIR another cache folder.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
version=4.12.0.88  # opencv-python's version: OpenCV 4.12.0, packaging revision 88
sha256=8b738389cede219405f6f3880b851efa3415ccd674752219377353f017d2994d
pypi=${ANV1_PYPI:-https://pypi.org}
cache=${ANV1_OPENCV_CACHE_DIR:-$root/.cache/opencv}  # elsewhere: give CMake -DANV1_OPENCV_CACHE=<it>/install
prefix="$cache/install"
jobs=$(nproc 2>/dev/null || echo 2)

if [ "${ANV1_OPENCV:-auto}" = system ]; then exit 0; fi

options=(-DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON -DBUILD_LIST=core,imgproc,imgcodecs,videoio,dnn
  -DBUILD_TESTS=OFF -DBUILD_PERF_TESTS=OFF -DBUILD_EXAMPLES=OFF -DBUILD_opencv_apps=OFF -DBUILD_DOCS=OFF
  -DBUILD_JAVA=OFF -DBUILD_opencv_python3=OFF -DBUILD_opencv_python2=OFF -DOPENCV_GENERATE_PKGCONFIG=OFF
  -DWITH_IPP=OFF -DWITH_ITT=OFF -DWITH_OPENCL=OFF -DOPENCV_DNN_OPENCL=OFF -DWITH_ADE=OFF -DWITH_LAPACK=OFF
  -DWITH_EIGEN=OFF -DWITH_KLEIDICV=OFF -DWITH_FASTCV=OFF -DWITH_CAROTENE=OFF -DWITH_FLATBUFFERS=OFF
  -DWITH_PROTOBUF=ON -DBUILD_PROTOBUF=ON
  -DWITH_FFMPEG=OFF -DWITH_GSTREAMER=OFF -DWITH_V4L=OFF -DWITH_1394=OFF -DWITH_VA=OFF -DWITH_GTK=OFF -DWITH_QT=OFF
  -DBUILD_PNG=OFF -DBUILD_JPEG=OFF -DBUILD_ZLIB=OFF -DWITH_SPNG=OFF -DWITH_TIFF=OFF -DWITH_WEBP=ON -DBUILD_WEBP=OFF
  -DWITH_OPENJPEG=OFF -DWITH_JASPER=OFF -DWITH_OPENEXR=OFF -DWITH_AVIF=OFF -DWITH_IMGCODEC_HDR=OFF
  -DWITH_IMGCODEC_SUNRASTER=OFF -DWITH_IMGCODEC_PFM=OFF)
recipe="opencv-python $version sha256 $sha256 ${options[*]}"

mkdir -p "$cache"
exec 9>"$cache/.lock"
flock 9  # one build at a time: tools/run.sh and tools/test.sh may start together
if [ -f "$prefix/.anv1-recipe" ] && [ "$(cat "$prefix/.anv1-recipe")" = "$recipe" ]; then
  echo "$prefix"
  exit 0
fi
# Another recipe's build is not this one: unstamped, CMake leaves it alone even if this run fails.
rm -f "$prefix/.anv1-recipe"

fallback() {
  echo "setup-opencv: $1; anv1 builds against the system's OpenCV instead (Debian 12: 4.6, LocNet ~1.7x slower)" >&2
  exit 0
}

tarball="$cache/opencv-python-$version.tar.gz"
if ! echo "$sha256  $tarball" | sha256sum -c --status 2>/dev/null; then
  # The project's JSON (its releases by version): served by PyPI and by its mirrors alike.
  index="$pypi/pypi/opencv-python/json"
  url=$(curl -fsSL --connect-timeout 30 "$index" 2>/dev/null | python3 -c '
import json, sys, urllib.parse
for f in json.load(sys.stdin)["releases"].get(sys.argv[2], []):
    if f["packagetype"] == "sdist":
        print(urllib.parse.urljoin(sys.argv[1], f["url"]))
' "$index" "$version" 2>/dev/null) || fallback "PyPI did not answer for opencv-python ($index)"
  [ -n "$url" ] || fallback "PyPI lists no source distribution of opencv-python $version"
  echo "setup-opencv: downloading $url" >&2
  curl -fsSL --connect-timeout 30 -o "$tarball.part" "$url" || fallback "could not download $url"
  mv "$tarball.part" "$tarball"
  echo "$sha256  $tarball" | sha256sum -c --status || { rm -f "$tarball"; fallback "$tarball: sha256 mismatch"; }
fi

work="$cache/work"
rm -rf "$work"
mkdir -p "$work"
echo "setup-opencv: building OpenCV ${version%.*} into $prefix, about 10 minutes on 2 cores" >&2
tar -xzf "$tarball" -C "$work" "opencv-python-$version/opencv" || fallback "could not unpack $tarball"
src="$work/opencv-python-$version/opencv"
cmake -S "$src" -B "$work/build" -G Ninja -DCMAKE_INSTALL_PREFIX="$prefix" "${options[@]}" >"$cache/configure.log" 2>&1 \
  || fallback "configuring OpenCV failed (see $cache/configure.log)"
cmake --build "$work/build" -j "$jobs" >"$cache/build.log" 2>&1 || fallback "building OpenCV failed (see $cache/build.log)"
# Installed into its final folder (the libraries' install names point there), then stamped: a run cut
# short leaves no stamp, so the next run builds again.
rm -rf "$prefix"
cmake --install "$work/build" >"$cache/install.log" 2>&1 || fallback "installing OpenCV failed (see $cache/install.log)"
echo "$recipe" >"$prefix/.anv1-recipe"
rm -rf "$work"
echo "$prefix"
