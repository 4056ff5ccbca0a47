#!/usr/bin/env python3
"""Makes footlight's own texture images: the conformance scenes' (tests/scenes/textures/)
and the examples' (assets/textures/). Deterministic: the same bytes on every run, so
`python3 tools/make_textures.py --check` can tell whether the committed files are these.

Pure Python (zlib), no imaging library: each picture is a function of its texel."""

import math
import struct
import sys
import zlib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def png(width, height, pixel, channels=3, bit_depth=8, colour_type=None, palette=None):
    """PNG bytes; `pixel(x, y)` gives a tuple of `channels` ints (row 0 at the top)."""
    colour_type = colour_type if colour_type is not None else {1: 0, 2: 4, 3: 2, 4: 6}[channels]
    rows = bytearray()
    for y in range(height):
        rows.append(0)
        for x in range(width):
            for c in pixel(x, y):
                rows.extend(c.to_bytes(bit_depth // 8, "big"))

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    header = struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0)
    out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header)
    if palette is not None:
        out += chunk(b"PLTE", bytes(c for rgb in palette for c in rgb))
    return out + chunk(b"IDAT", zlib.compress(bytes(rows), 9)) + chunk(b"IEND", b"")


def checker(n, square, a, b):
    return lambda x, y: a if (x // square + y // square) % 2 == 0 else b


def hash01(x, y, seed):
    """A repeatable pseudo-random number in [0, 1) for a texel."""
    h = (x * 374761393 + y * 668265263 + seed * 2147483647) & 0xFFFFFFFF
    h = ((h ^ (h >> 13)) * 1274126177) & 0xFFFFFFFF
    return ((h ^ (h >> 16)) & 0xFFFFFF) / float(1 << 24)


def value_noise(x, y, cell, seed, period):
    """Smooth noise: hashed values on a grid of `cell` texels, blended with smoothstep;
    the grid repeats every `period` cells, so the texture tiles."""
    gx, gy = x / cell, y / cell
    x0, y0 = int(math.floor(gx)), int(math.floor(gy))
    fx, fy = gx - x0, gy - y0
    sx, sy = fx * fx * (3 - 2 * fx), fy * fy * (3 - 2 * fy)

    def v(i, j):
        return hash01(i % period, j % period, seed)

    top = v(x0, y0) * (1 - sx) + v(x0 + 1, y0) * sx
    bottom = v(x0, y0 + 1) * (1 - sx) + v(x0 + 1, y0 + 1) * sx
    return top * (1 - sy) + bottom * sy


def wood(x, y):
    """Wood grain along x: rings warped by noise, light and dark browns (256x256, tiles)."""
    warp = value_noise(x, y, 32, 7, 8) * 6.0 + value_noise(x, y, 8, 3, 32) * 0.8
    rings = 0.5 + 0.5 * math.sin((y / 256.0) * 2 * math.pi * 9 + warp)
    fibre = value_noise(x, y * 8, 4, 11, 64 * 8) * 0.15
    t = min(1.0, max(0.0, rings * 0.85 + fibre))
    light, dark = (178, 124, 74), (96, 58, 30)
    return tuple(int(round(d + (l - d) * t)) for l, d in zip(light, dark))


def snow(x, y):
    """Snow: soft bluish-white drifts with rare bright sparkles (256x256, tiles)."""
    drift = 0.9 + 0.1 * value_noise(x, y, 32, 5, 8)
    sparkle = hash01(x, y, 19) > 0.985
    base = (int(226 * drift), int(234 * drift), int(250 * drift))
    return (255, 255, 255) if sparkle else base


def sparkle_specular(x, y):
    """The snow's specular map: dim everywhere, full on the sparkles."""
    return (255, 255, 255) if hash01(x, y, 19) > 0.985 else (60, 60, 70)


def bark(x, y):
    """Pine needles and bark for the pines: dark greens with streaks (128x128, tiles)."""
    streak = value_noise(x * 4, y, 16, 23, 32)
    speck = hash01(x, y, 29)
    g = 0.55 + 0.45 * streak
    return (int(30 * g + 10 * speck), int(90 * g + 20 * speck), int(40 * g))


TEXTURES = {
    # Conformance: two colours far apart in every channel, 8x8 texels of one texel each.
    "tests/scenes/textures/checker8.png": lambda: png(8, 8, checker(8, 1, (230, 70, 40), (30, 90, 210))),
    # Conformance: 64x64 texels in squares of 4, for minification.
    "tests/scenes/textures/checker64.png": lambda: png(64, 64, checker(64, 4, (250, 250, 250), (20, 20, 20))),
    # Conformance: 4x4 texels, each its own colour, so wrap and clamp show at the edges.
    "tests/scenes/textures/tiles4.png": lambda: png(
        4, 4, lambda x, y: (40 + 60 * x, 40 + 60 * y, 200 - 40 * ((x + y) % 3))),
    # Conformance: a specular map, bright in one half.
    "tests/scenes/textures/half_specular.png": lambda: png(
        16, 16, lambda x, y: (255, 255, 255) if x < 8 else (40, 40, 40)),
    # Format tests (tests/textures.rs): a palette PNG of 2x2 texels.
    "tests/scenes/textures/palette.png": lambda: png(
        2, 2, lambda x, y: ((x + 2 * y),), channels=1, colour_type=3,
        palette=[(255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 255)]),
    # Example textures (scripts/north_pole.rhai).
    "assets/textures/wood.png": lambda: png(256, 256, wood),
    "assets/textures/snow.png": lambda: png(256, 256, snow),
    "assets/textures/snow_sparkle.png": lambda: png(256, 256, sparkle_specular),
    "assets/textures/pine_needles.png": lambda: png(128, 128, bark),
}


def main():
    check = "--check" in sys.argv[1:]
    stale = []
    for name, make in TEXTURES.items():
        path = ROOT / name
        data = make()
        if check:
            if not path.exists() or path.read_bytes() != data:
                stale.append(name)
            continue
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data)
        print(f"wrote {name} ({len(data)} bytes)")
    if stale:
        print("not what tools/make_textures.py makes: " + ", ".join(stale), file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
