#!/usr/bin/env python3
"""A .hair file to USD BasisCurves, for Houdini, Maya or Blender.

    tools/hair_to_usd.py IN.hair OUT.usd[a|c] [--basis linear|catmullRom|bspline] [--up-axis Y|Z]
                         [--meters-per-unit M] [--prim /Hair/Strands]

Needs usd-core from PyPI (`pip install usd-core`). Writes one BasisCurves
prim: curveVertexCounts, points, widths per vertex (the .hair thickness,
a diameter as USD's widths are), and primvars:displayColor per vertex when
the file has colours. `linear` (default) keeps the polylines exactly;
`catmullRom` and `bspline` make cubic curves of the points with wrap
"pinned", so each reaches its root and tip. The .hair format has no up axis
and no units: --up-axis (default Z, as Cem Yuksel's models are) and
--meters-per-unit (default 0.01) only set the stage's metadata, the
coordinates are unchanged. Exits 2 with a message on bad input.
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hair_io  # noqa: E402


def fail(message):
    print("hair_to_usd.py: error: " + message, file=sys.stderr)
    sys.exit(2)


try:
    from pxr import Gf, Sdf, Usd, UsdGeom, Vt
except ImportError:
    fail("needs usd-core (pip install usd-core)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("hair")
    parser.add_argument("usd")
    parser.add_argument("--basis", choices=("linear", "catmullRom", "bspline"), default="linear")
    parser.add_argument("--up-axis", choices=("Y", "Z"), default="Z")
    parser.add_argument("--meters-per-unit", type=float, default=0.01)
    parser.add_argument("--prim", default="/Hair/Strands")
    args = parser.parse_args()
    try:
        counts, points, thickness, colors = hair_io.read_hair(args.hair)
    except (hair_io.HairError, OSError) as e:
        fail(str(e))
    stage = Usd.Stage.CreateNew(args.usd)
    if stage is None:
        fail(args.usd + ": cannot create the USD file")
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y if args.up_axis == "Y" else UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, args.meters_per_unit)
    path = Sdf.Path(args.prim)
    for ancestor in reversed(path.GetParentPath().GetPrefixes()):
        UsdGeom.Xform.Define(stage, ancestor)
    curves = UsdGeom.BasisCurves.Define(stage, path)
    stage.SetDefaultPrim(stage.GetPrimAtPath(path.GetPrefixes()[0]))
    if args.basis == "linear":
        curves.CreateTypeAttr(UsdGeom.Tokens.linear)
    else:
        curves.CreateTypeAttr(UsdGeom.Tokens.cubic)
        curves.CreateBasisAttr(args.basis)
        curves.CreateWrapAttr(UsdGeom.Tokens.pinned)
    curves.CreateCurveVertexCountsAttr(Vt.IntArray(counts))
    curves.CreatePointsAttr(Vt.Vec3fArray([Gf.Vec3f(*p) for p in points]))
    curves.CreateWidthsAttr(Vt.FloatArray(thickness))
    curves.SetWidthsInterpolation(UsdGeom.Tokens.vertex)
    if colors is not None:
        color = curves.CreateDisplayColorPrimvar(UsdGeom.Tokens.vertex)
        color.Set(Vt.Vec3fArray([Gf.Vec3f(*c) for c in colors]))
    stage.GetRootLayer().Save()
    print("hair_to_usd.py: %d strands, %d points -> %s" % (len(counts), len(points), args.usd))


if __name__ == "__main__":
    main()
