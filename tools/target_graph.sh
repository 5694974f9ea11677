#!/usr/bin/env bash
# Draws the CMake target graph (the libraries, the CLI and their third-party packages) into
# docs/targets.png with `cmake --graphviz` and Graphviz's dot (Debian package graphviz).
#   tools/target_graph.sh [OUT.png]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/docs/targets.png}
work=$root/build-graph
mkdir -p "$work"
# Tests, benchmarks and the fuzz target are left out; so are the warning flags' interface target and
# the OpenCV modules' own inner dependencies.
cat > "$work/CMakeGraphVizOptions.cmake" <<'OPTS'
set(GRAPHVIZ_GRAPH_NAME "anv1")
set(GRAPHVIZ_IGNORE_TARGETS "anv1_warnings;GTest::.*;gtest.*;gmock.*;Threads::Threads")
set(GRAPHVIZ_GENERATE_PER_TARGET FALSE)
set(GRAPHVIZ_GENERATE_DEPENDERS FALSE)
set(GRAPHVIZ_EXTERNAL_LIBS TRUE)
set(GRAPHVIZ_INTERFACE_LIBS TRUE)
OPTS
cmake -S "$root" -B "$work" -G Ninja -DANV1_BUILD_TESTS=OFF -DANV1_BUILD_BENCH=OFF --graphviz="$work/anv1.dot" >/dev/null
# Keep the graph readable: drop the legend and the plain system libraries (a file path or a bare
# library name such as m or dl) that OpenCV, MuJoCo and OSMesa bring in, with their edges.
python3 - "$work/anv1.dot" "$work/anv1.clean.dot" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
text = re.sub(r"subgraph clusterLegend \{.*?\n\}\n", "", text, flags=re.S)
plain = set()
for node, label in re.findall(r'"(node\d+)" \[ label = "([^"]*)"', text):
    if label.startswith("/") or label.startswith("-") or "::" not in label and not label.startswith(("anv1", "opencv")):
        plain.add(node)
keep = [l for l in text.splitlines() if not any(re.search(r'"%s"' % n, l) for n in plain)]
open(sys.argv[2], "w").write("\n".join(keep) + "\n")
PY
dot -Tpng -Gdpi=110 -Grankdir=BT "$work/anv1.clean.dot" -o "$out"
echo "wrote $out"
