#!/usr/bin/env python3
"""Writes the showcase scenes' procedural assets (scenes/README.md, showcase/):

  scenes/showcase/head.obj        a stylised head and neck, +y up, about 2
                                  units tall, star-shaped about the origin (the
                                  scalp's "center" in the scenes: what the
                                  groom generator needs of a mesh)
  scenes/showcase/pebble.obj      a bumpy pebble 2.6 x 1.5 x 1.8 units,
                                  star-shaped about the origin (the fur-covered
                                  shape)
  scenes/showcase/studio_sky.exr  a 1024x512 equirectangular environment: a warm
                                  key softbox, a cool fill, a sky gradient and
                                  a dim floor

Both are made here from formulas, so they are this project's own (the
project's licence). Run from the repository root: tools/make_showcase_assets.py
"""
import math
import os
import struct
import sys
import zlib


def head_radius(x, y, z):
    """Distance from the centre to the surface along the unit direction."""
    # Cranium: an ellipsoid, a little narrower than deep.
    rx, ry, rz = 0.78, 1.0, 0.9
    r = 1.0 / math.sqrt((x / rx) ** 2 + (y / ry) ** 2 + (z / rz) ** 2)
    # Jaw and chin: the lower face narrows sideways and juts forward a little.
    if y < 0:
        down = -y
        r *= 1.0 - 0.22 * down * abs(x) / max(1e-6, math.hypot(x, z))
        r *= 1.0 + 0.12 * down * max(0.0, z) ** 2
    # Nose: a bump on the front, below the middle.
    nose = math.exp(-((x / 0.12) ** 2 + ((y + 0.12) / 0.2) ** 2)) * max(0.0, z) ** 8
    r += 0.12 * nose
    # Neck: a cylinder of radius 0.42 below the head down to y = -2.0; the
    # surface is the farther of head and neck (a union of shapes star-shaped
    # about the same centre is star-shaped).
    if y < -1e-6:
        ring = math.hypot(x, z)
        wall = 0.42 / ring if ring > 1e-9 else float("inf")
        bottom = 2.0 / -y
        r = max(r, min(wall, bottom))
    return r


def pebble_radius(x, y, z):
    r = 1.0 / math.sqrt((x / 1.3) ** 2 + (y / 0.75) ** 2 + (z / 0.9) ** 2)
    return r * (1.0 + 0.06 * math.sin(3 * x + 1) * math.cos(2 * z) + 0.04 * math.sin(4 * y + 2 * x))


def write_radial_mesh(path, radius, what, latitudes=48, longitudes=72):
    """A UV sphere whose vertices lie radius(direction) from the origin."""
    vertices, faces = [], []
    # Poles as single vertices, rings in between.
    vertices.append((0.0, radius(0, 1, 0), 0.0))
    for i in range(1, latitudes):
        theta = math.pi * i / latitudes
        for j in range(longitudes):
            phi = 2 * math.pi * j / longitudes
            d = (math.sin(theta) * math.cos(phi), math.cos(theta), math.sin(theta) * math.sin(phi))
            r = radius(*d)
            vertices.append(tuple(r * c for c in d))
    vertices.append((0.0, -radius(0, -1, 0), 0.0))
    ring = lambda i, j: 2 + (i - 1) * longitudes + j % longitudes  # 1-based OBJ index
    bottom = len(vertices)
    for j in range(longitudes):
        faces.append((1, ring(1, j + 1), ring(1, j)))
        faces.append((bottom, ring(latitudes - 1, j), ring(latitudes - 1, j + 1)))
    for i in range(1, latitudes - 1):
        for j in range(longitudes):
            faces.append((ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)))
            faces.append((ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)))
    with open(path, "w") as f:
        f.write("# Procedural %s, tools/make_showcase_assets.py (this project's licence)\n" % what)
        for v in vertices:
            f.write("v %.5f %.5f %.5f\n" % v)
        for a, b, c in faces:
            f.write("f %d %d %d\n" % (a, b, c))


def sky(dx, dy, dz):
    """Radiance towards the unit direction (+y up)."""
    def lobe(cx, cy, cz, sharpness):
        n = math.sqrt(cx * cx + cy * cy + cz * cz)
        cos = (dx * cx + dy * cy + dz * cz) / n
        return math.exp(sharpness * (cos - 1.0))

    if dy > 0:
        base = [0.30 + 0.25 * dy, 0.36 + 0.28 * dy, 0.45 + 0.35 * dy]
    else:
        base = [0.10, 0.09, 0.08]
    key = 14.0 * lobe(0.6, 0.7, 0.5, 40.0)   # warm softbox, upper front right
    fill = 2.0 * lobe(-0.8, 0.3, 0.3, 10.0)   # cool fill from the left
    rim = 6.0 * lobe(-0.2, 0.5, -0.9, 30.0)   # rim light from behind
    return [base[0] + key * 1.0 + fill * 0.6 + rim * 0.9,
            base[1] + key * 0.85 + fill * 0.75 + rim * 0.95,
            base[2] + key * 0.7 + fill * 1.0 + rim * 1.0]


def zip_scanline(raw):
    """One scanline's bytes as OpenEXR's ZIPS compression stores them: bytes
    split into the even-indexed then the odd-indexed ones, each byte replaced
    by its difference from the one before plus 128 (mod 256), then zlib; or
    the raw bytes when that is no smaller (the reader tells by the size)."""
    split = raw[0::2] + raw[1::2]
    predicted = bytearray(split)
    for i in range(len(split) - 1, 0, -1):
        predicted[i] = (split[i] - split[i - 1] + 128) & 0xFF
    packed = zlib.compress(bytes(predicted), 9)
    return packed if len(packed) < len(raw) else raw


def write_exr(path, width=1024, height=512):
    """A scanline EXR of half B, G, R channels, ZIPS-compressed. 1024 x 512
    so that its texels (radiance is constant per texel) are a few pixels wide
    behind a 512 x 512 showcase image at 40 degrees, not visible blocks."""
    def attribute(name, kind, data):
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(data)) + data

    channels = b"".join(c.encode() + b"\0" + struct.pack("<iB3xii", 1, 0, 1, 1) for c in "BGR") + b"\0"
    box = struct.pack("<iiii", 0, 0, width - 1, height - 1)
    header = (struct.pack("<ii", 20000630, 2)
              + attribute("channels", "chlist", channels)
              + attribute("compression", "compression", b"\2")
              + attribute("dataWindow", "box2i", box)
              + attribute("displayWindow", "box2i", box)
              + attribute("lineOrder", "lineOrder", b"\0")
              + attribute("pixelAspectRatio", "float", struct.pack("<f", 1.0))
              + attribute("screenWindowCenter", "v2f", struct.pack("<ff", 0.0, 0.0))
              + attribute("screenWindowWidth", "float", struct.pack("<f", 1.0))
              + b"\0")
    lines = []
    for row in range(height):
        theta = math.pi * (row + 0.5) / height
        pixels = []
        for col in range(width):
            phi = 2 * math.pi * (col + 0.5) / width
            pixels.append(sky(math.sin(theta) * math.cos(phi), math.cos(theta), math.sin(theta) * math.sin(phi)))
        raw = b"".join(struct.pack("<%de" % width, *[p[c] for p in pixels]) for c in (2, 1, 0))
        data = zip_scanline(raw)
        lines.append(struct.pack("<ii", row, len(data)) + data)
    offset = len(header) + 8 * height
    table = b""
    for line in lines:
        table += struct.pack("<Q", offset)
        offset += len(line)
    with open(path, "wb") as f:
        f.write(header + table + b"".join(lines))


if __name__ == "__main__":
    root = sys.argv[1] if len(sys.argv) > 1 else "."
    if not os.path.isdir(root + "/scenes/showcase"):
        sys.exit("make_showcase_assets.py: %s/scenes/showcase is not a directory (give the repository root)" % root)
    # Coarse: the renderer intersects triangles by brute force.
    write_radial_mesh(root + "/scenes/showcase/head.obj", head_radius, "head and neck", 18, 26)
    write_radial_mesh(root + "/scenes/showcase/pebble.obj", pebble_radius, "pebble", 12, 18)
    write_exr(root + "/scenes/showcase/studio_sky.exr")
