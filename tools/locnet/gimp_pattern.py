#!/usr/bin/python3
"""Converts GIMP patterns (.pat) to PNG: tools/locnet/gimp_pattern.py SRC_DIR OUT_DIR.

A .pat file is a big-endian header (header size, version 1, width, height, bytes per pixel 1-4, the
magic "GPAT", a NUL-terminated name) followed by width x height pixels, row-major, gray, gray + alpha,
RGB or RGBA. The PNGs are RGB (gray repeated, alpha dropped), named <folder>_<file>.png after the
pattern's folder (Wood_pine.png). Patterns smaller than 16 pixels on a side are skipped.
"""
import pathlib
import struct
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import pngio  # noqa: E402


def read_pat(path):
    data = path.read_bytes()
    if len(data) < 24:
        raise ValueError(f"{path}: shorter than a pattern header")
    header, version, w, h, depth = struct.unpack(">5I", data[:20])
    if data[20:24] != b"GPAT" or version != 1 or depth not in (1, 2, 3, 4) or header < 24:
        raise ValueError(f"{path}: not a GIMP pattern (version 1)")
    if w * h * depth > 64 << 20 or len(data) < header + w * h * depth:
        raise ValueError(f"{path}: {w}x{h}x{depth} pixels do not fit the file")
    a = np.frombuffer(data, dtype=np.uint8, count=w * h * depth, offset=header).reshape(h, w, depth)
    if depth <= 2:
        a = np.repeat(a[:, :, :1], 3, axis=2)
    return np.ascontiguousarray(a[:, :, :3])


def main():
    src, out = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)
    n = 0
    for p in sorted(src.rglob("*.pat")):
        a = read_pat(p)
        if min(a.shape[:2]) < 16:
            continue
        pngio.write_png(out / f"{p.parent.name}_{p.stem}.png", a)
        n += 1
    print(f"gimp_pattern: {n} patterns to {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
