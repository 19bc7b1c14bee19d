"""Cem Yuksel's .hair format for the tools (usd_to_hair.py, hair_to_usd.py).

The header is 128 bytes: "HAIR", then little-endian uint32 strand count,
point count, array flags (1 segments, 2 points, 4 thickness, 8
transparency, 16 colour), default segment count, float default thickness,
default transparency, default colour (3 floats) and 88 bytes of text. The
arrays follow in that order: uint16 segments per strand, float3 points,
float thickness, float transparency, float3 colour, each per point. A
strand of n segments has n + 1 points. `thickness` is a **diameter** (hairvk
halves it into a radius); the format has no units and no up axis.
"""

import struct

SEGMENTS, POINTS, THICKNESS, TRANSPARENCY, COLOR = 1, 2, 4, 8, 16


class HairError(Exception):
    pass


def read_hair(path):
    """(point counts per strand, points, thicknesses, colours or None)."""
    with open(path, "rb") as f:
        data = f.read()
    if len(data) < 128 or data[:4] != b"HAIR":
        raise HairError(path + ": not a .hair file (no HAIR signature)")
    strands, points, flags, default_segments = struct.unpack_from("<4I", data, 4)
    default_thickness = struct.unpack_from("<f", data, 20)[0]
    default_color = struct.unpack_from("<3f", data, 28)
    offset = 128

    def take(count, fmt):
        nonlocal offset
        size = struct.calcsize("<" + fmt) * count
        if offset + size > len(data):
            raise HairError(path + ": truncated")
        values = struct.unpack_from("<%d%s" % (count, fmt), data, offset)
        offset += size
        return values

    segments = take(strands, "H") if flags & SEGMENTS else (default_segments,) * strands
    if not flags & POINTS:
        raise HairError(path + ": has no point array")
    coords = take(3 * points, "f")
    thickness = list(take(points, "f")) if flags & THICKNESS else [default_thickness] * points
    if flags & TRANSPARENCY:
        take(points, "f")
    colors = None
    if flags & COLOR:
        c = take(3 * points, "f")
        colors = [c[3 * i:3 * i + 3] for i in range(points)]
    counts = [s + 1 for s in segments]
    if sum(counts) != points:
        raise HairError(path + ": segment counts add up to %d points, the header says %d" % (sum(counts), points))
    return counts, [coords[3 * i:3 * i + 3] for i in range(points)], thickness, colors


def write_hair(path, counts, points, thickness, colors=None, info=""):
    if any(c < 2 or c > 65536 for c in counts):
        raise HairError(path + ": every strand needs 2 to 65536 points (the segment count is 16-bit)")
    flags = SEGMENTS | POINTS | THICKNESS | (COLOR if colors is not None else 0)
    header = b"HAIR" + struct.pack("<4I", len(counts), len(points), flags, 0)
    header += struct.pack("<5f", 1.0, 0.0, 1.0, 1.0, 1.0)
    header += info.encode("ascii", "replace")[:87].ljust(88, b"\0")
    parts = [header, struct.pack("<%dH" % len(counts), *[c - 1 for c in counts]),
             struct.pack("<%df" % (3 * len(points)), *[x for p in points for x in p]),
             struct.pack("<%df" % len(thickness), *thickness)]
    if colors is not None:
        parts.append(struct.pack("<%df" % (3 * len(colors)), *[x for c in colors for x in c]))
    with open(path, "wb") as f:
        f.write(b"".join(parts))
