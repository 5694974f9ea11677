"""PNG reading for the LocNet tools through libpng's simplified API (ctypes).

Debian's python3 here has neither PIL nor cv2; libpng is the decoder OpenCV itself uses, so the
training script, the reference recorder and the C++ LocNet see the same pixels. Images come back as
uint8 numpy arrays (H, W, C) in the file's own channel layout (1 gray, 2 gray+alpha, 3 RGB, 4 RGBA),
with no colour or gamma conversion; to_rgb() applies the same conversion as the C++ preprocessing.
"""
import ctypes
import ctypes.util

import numpy as np

_FLAG_ALPHA = 0x01
_FLAG_COLOR = 0x02
_FLAG_LINEAR = 0x04
_FLAG_COLORMAP = 0x08
_IMAGE_VERSION = 1


class _PngImage(ctypes.Structure):
    _fields_ = [("opaque", ctypes.c_void_p), ("version", ctypes.c_uint32), ("width", ctypes.c_uint32),
                ("height", ctypes.c_uint32), ("format", ctypes.c_uint32), ("flags", ctypes.c_uint32),
                ("colormap_entries", ctypes.c_uint32), ("warning_or_error", ctypes.c_uint32),
                ("message", ctypes.c_char * 64)]


def _load_lib():
    name = ctypes.util.find_library("png16") or "libpng16.so.16"
    lib = ctypes.CDLL(name)
    lib.png_image_begin_read_from_file.argtypes = [ctypes.POINTER(_PngImage), ctypes.c_char_p]
    lib.png_image_begin_read_from_file.restype = ctypes.c_int
    lib.png_image_finish_read.argtypes = [ctypes.POINTER(_PngImage), ctypes.c_void_p, ctypes.c_void_p,
                                          ctypes.c_int32, ctypes.c_void_p]
    lib.png_image_finish_read.restype = ctypes.c_int
    lib.png_image_free.argtypes = [ctypes.POINTER(_PngImage)]
    lib.png_image_free.restype = None
    return lib


_lib = None


def read_png(path):
    """Reads an 8-bit PNG into a uint8 array (H, W, C); raises ValueError on anything else."""
    global _lib
    if _lib is None:
        _lib = _load_lib()
    img = _PngImage()
    img.version = _IMAGE_VERSION
    if not _lib.png_image_begin_read_from_file(ctypes.byref(img), str(path).encode()):
        raise ValueError(f"{path}: not a readable PNG ({img.message.decode(errors='replace')})")
    try:
        fmt = img.format
        if fmt & _FLAG_LINEAR:
            raise ValueError(f"{path}: 16-bit PNGs are not supported")
        if fmt & _FLAG_COLORMAP:
            # Palette images: expand to RGB(A) (a table lookup, no gamma involved at 8 bits).
            fmt = _FLAG_COLOR | (fmt & _FLAG_ALPHA)
            img.format = fmt
        channels = (3 if fmt & _FLAG_COLOR else 1) + (1 if fmt & _FLAG_ALPHA else 0)
        buf = np.empty((img.height, img.width, channels), dtype=np.uint8)
        if not _lib.png_image_finish_read(ctypes.byref(img), None, buf.ctypes.data_as(ctypes.c_void_p), 0, None):
            raise ValueError(f"{path}: PNG decode failed ({img.message.decode(errors='replace')})")
        return buf
    finally:
        _lib.png_image_free(ctypes.byref(img))


def to_rgb(a):
    """(H, W, C) uint8 -> (H, W, 3) RGB as the C++ LocNet converts: gray is replicated, alpha dropped."""
    if a.ndim == 2:
        a = a[:, :, None]
    c = a.shape[2]
    if c == 3:
        return a
    if c == 4:
        return np.ascontiguousarray(a[:, :, :3])
    if c in (1, 2):
        return np.ascontiguousarray(np.repeat(a[:, :, :1], 3, axis=2))
    raise ValueError(f"unsupported channel count {c}")


def write_png(path, a):
    """Writes a uint8 array (H, W) or (H, W, C), C in 1..4, as an 8-bit PNG (filter 0, zlib level 6)."""
    import struct
    import zlib
    a = np.asarray(a, dtype=np.uint8)
    if a.ndim == 2:
        a = a[:, :, None]
    h, w, c = a.shape
    colour_type = {1: 0, 2: 4, 3: 2, 4: 6}[c]
    raw = b"".join(b"\x00" + a[y].tobytes() for y in range(h))

    def chunk(tag, data):
        body = tag + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, colour_type, 0, 0, 0)) +
           chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))
    with open(path, "wb") as f:
        f.write(png)
