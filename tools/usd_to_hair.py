#!/usr/bin/env python3
"""USD BasisCurves (a groom from Houdini, Maya or Blender) to a .hair file.

    tools/usd_to_hair.py GROOM.usd[a|c] OUT.hair [--prim PATH] [--pieces N] [--up keep|y|z] [--scale S]

Needs usd-core from PyPI (`pip install usd-core`; it is not a Debian
package and the build does not use it). Reads every BasisCurves prim under
--prim (default: the whole stage) at the default time: curveVertexCounts,
points, widths (constant, uniform, varying or vertex), the type (linear or
cubic) with its basis (bezier, bspline, catmullRom) and wrap (nonperiodic,
periodic, pinned), the prim's local-to-world transform, and primvars:displayColor
(constant, uniform or per vertex) when present. Linear curves keep their
points; cubic ones are sampled at --pieces linear pieces a segment (default
4), so hairvk renders them with `curve_mode` "linear" or through them with
"catmull-rom". Widths are diameters in USD as thickness is in .hair; both
scale with the transform (cbrt |det|) and --scale. --up y|z rotates the
stage's up axis (its upAxis metadata) onto +y or +z; the default keeps the
coordinates. The stage's metersPerUnit is printed, not applied (hairvk has
no units; --scale converts). Exits 2 with a message on bad input.
"""

import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hair_io  # noqa: E402


def fail(message):
    print("usd_to_hair.py: error: " + message, file=sys.stderr)
    sys.exit(2)


try:
    from pxr import Gf, Usd, UsdGeom
except ImportError:
    fail("needs usd-core (pip install usd-core)")


def cubic_weights(basis, t):
    """Weights of a segment's 4 control points at t in [0, 1]."""
    s = 1 - t
    if basis == "bezier":
        return (s * s * s, 3 * t * s * s, 3 * t * t * s, t * t * t)
    if basis == "bspline":
        return (s * s * s / 6, (3 * t ** 3 - 6 * t * t + 4) / 6, (-3 * t ** 3 + 3 * t * t + 3 * t + 1) / 6, t ** 3 / 6)
    # Catmull-Rom (tension 1/2), through the middle two points.
    return (0.5 * (-t ** 3 + 2 * t * t - t), 0.5 * (3 * t ** 3 - 5 * t * t + 2), 0.5 * (-3 * t ** 3 + 4 * t * t + t),
            0.5 * (t ** 3 - t * t))


def segment_controls(count, basis, wrap):
    """Index quadruples of a cubic curve's segments, as UsdGeomBasisCurves defines them."""
    if basis == "bezier":
        if wrap == "periodic":
            return [tuple((3 * s + k) % count for k in range(4)) for s in range(count // 3)]
        return [tuple(3 * s + k for k in range(4)) for s in range((count - 1) // 3)]
    if wrap == "periodic":
        return [tuple((s + k) % count for k in range(4)) for s in range(count)]
    if wrap == "pinned":
        # Phantom end points (2 P0 - P1 and 2 Pn - Pn-1) make the curve reach both ends.
        indices = [-1] + list(range(count)) + [count]
        return [tuple(indices[s + k] for k in range(4)) for s in range(count - 1)]
    return [tuple(s + k for k in range(4)) for s in range(count - 3)]


def control(points, i):
    if i == -1:
        return tuple(2 * a - b for a, b in zip(points[0], points[1]))
    if i == len(points):
        return tuple(2 * a - b for a, b in zip(points[-1], points[-2]))
    return points[i]


def lerp(a, b, t):
    return a + (b - a) * t


def sample_curve(points, widths, curve_type, basis, wrap, pieces):
    """A curve's polyline: points and widths (widths per vertex, interpolated
    linearly along the curve's parameter for cubic curves)."""
    if curve_type == "linear":
        if wrap == "periodic":
            return points + [points[0]], widths + [widths[0]]
        return list(points), list(widths)
    segments = segment_controls(len(points), basis, wrap)
    if not segments:
        raise ValueError("%d points make no %s segment with wrap %s" % (len(points), basis, wrap))
    out_points, out_widths = [], []
    for s, quad in enumerate(segments):
        cps = [control(points, i) for i in quad]
        for j in range(0 if s == 0 else 1, pieces + 1):
            t = j / pieces
            w = cubic_weights(basis, t)
            out_points.append(tuple(sum(w[k] * cps[k][a] for k in range(4)) for a in range(3)))
            u = (s + t) / len(segments) * (len(widths) - 1)
            lo = min(int(u), len(widths) - 2) if len(widths) > 1 else 0
            out_widths.append(widths[0] if len(widths) == 1 else lerp(widths[lo], widths[lo + 1], u - lo))
    return out_points, out_widths


def up_rotation(stage_up, wanted):
    if wanted == "keep" or wanted == stage_up.lower():
        return Gf.Matrix4d(1)
    # Z up to Y up: -90 degrees about x; Y up to Z up: +90 degrees.
    angle = -90 if stage_up == "Z" else 90
    return Gf.Matrix4d().SetRotate(Gf.Rotation(Gf.Vec3d(1, 0, 0), angle))


def per_curve(values, interpolation, counts, curve, first, what):
    """The values of curve `curve` (vertices from `first`) as a per-vertex list."""
    n = counts[curve]
    if values is None or len(values) == 0:
        return None
    if interpolation == "constant":
        return [values[0]] * n
    if interpolation == "uniform":
        if len(values) != len(counts):
            raise ValueError("%s: %d uniform values for %d curves" % (what, len(values), len(counts)))
        return [values[curve]] * n
    if interpolation == "vertex":
        if len(values) < first + n:
            raise ValueError("%s: fewer vertex values than points" % what)
        return list(values[first:first + n])
    raise ValueError("%s: interpolation %s is not read" % (what, interpolation))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("usd")
    parser.add_argument("hair")
    parser.add_argument("--prim", default="/")
    parser.add_argument("--pieces", type=int, default=4)
    parser.add_argument("--up", choices=("keep", "y", "z"), default="keep")
    parser.add_argument("--scale", type=float, default=1.0)
    args = parser.parse_args()
    if args.pieces < 1:
        fail("--pieces must be at least 1")
    stage = Usd.Stage.Open(args.usd) if os.path.isfile(args.usd) else None
    if stage is None:
        fail(args.usd + ": cannot open the USD file")
    root = stage.GetPrimAtPath(args.prim)
    if not root:
        fail(args.usd + ": no prim " + args.prim)
    stage_up = UsdGeom.GetStageUpAxis(stage)
    rotation = up_rotation(stage_up, args.up)
    time = Usd.TimeCode.Default()
    cache = UsdGeom.XformCache(time)
    counts_out, points_out, thickness_out, colors_out = [], [], [], []
    any_color = False
    for prim in Usd.PrimRange(root):
        if not prim.IsA(UsdGeom.BasisCurves):
            continue
        curves = UsdGeom.BasisCurves(prim)
        where = "%s: %s" % (args.usd, prim.GetPath())
        counts = list(curves.GetCurveVertexCountsAttr().Get(time) or [])
        points = curves.GetPointsAttr().Get(time) or []
        if sum(counts) != len(points):
            fail("%s: curveVertexCounts add up to %d, there are %d points" % (where, sum(counts), len(points)))
        curve_type = curves.GetTypeAttr().Get(time) or "cubic"
        basis = curves.GetBasisAttr().Get(time) or "bezier"
        wrap = curves.GetWrapAttr().Get(time) or "nonperiodic"
        if curve_type == "cubic" and basis not in ("bezier", "bspline", "catmullRom"):
            fail("%s: basis %s is not read" % (where, basis))
        matrix = cache.GetLocalToWorldTransform(prim) * rotation
        scale = abs(matrix.ExtractRotationMatrix().GetDeterminant()) ** (1 / 3) * args.scale
        widths = curves.GetWidthsAttr().Get(time)
        width_interpolation = curves.GetWidthsInterpolation()
        if width_interpolation == "varying":
            width_interpolation = "vertex" if widths is not None and len(widths) == len(points) else "varying"
        color_primvar = UsdGeom.PrimvarsAPI(prim).GetPrimvar("displayColor")
        colors = color_primvar.ComputeFlattened(time) if color_primvar and color_primvar.HasValue() else None
        color_interpolation = color_primvar.GetInterpolation() if colors is not None else None
        first = 0
        for c, n in enumerate(counts):
            try:
                vertex_widths = per_curve(widths, width_interpolation, counts, c, first, "widths") or [1.0] * n
                vertex_colors = per_curve(colors, color_interpolation, counts, c, first, "displayColor")
                curve_points = [tuple(matrix.Transform(Gf.Vec3d(*p)) * args.scale) for p in points[first:first + n]]
                sampled, sampled_widths = sample_curve(curve_points, [float(w) for w in vertex_widths], curve_type,
                                                       basis, wrap, args.pieces)
            except ValueError as e:
                fail("%s, curve %d: %s" % (where, c, e))
            if any(not math.isfinite(x) for p in sampled for x in p):
                fail("%s, curve %d: a point is not finite" % (where, c))
            counts_out.append(len(sampled))
            points_out.extend(sampled)
            thickness_out.extend(w * scale for w in sampled_widths)
            if vertex_colors is not None:
                any_color = True
                mean = tuple(sum(v[k] for v in vertex_colors) / n for k in range(3))
            else:
                mean = (1.0, 1.0, 1.0)
            colors_out.extend([mean] * len(sampled))
            first += n
    if not counts_out:
        fail(args.usd + ": no BasisCurves under " + args.prim)
    try:
        hair_io.write_hair(args.hair, counts_out, points_out, thickness_out, colors_out if any_color else None,
                           "usd_to_hair.py from " + os.path.basename(args.usd))
    except (hair_io.HairError, OSError) as e:
        fail(str(e))
    print("usd_to_hair.py: %d strands, %d points; stage upAxis %s%s, metersPerUnit %g" % (
        len(counts_out), len(points_out), stage_up, "" if args.up == "keep" else " -> " + args.up.upper(),
        UsdGeom.GetStageMetersPerUnit(stage)))


if __name__ == "__main__":
    main()
