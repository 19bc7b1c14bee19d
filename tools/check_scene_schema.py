#!/usr/bin/env python3
"""Checks docs/scene.schema.json (JSON Schema 2020-12) against the scenes:
every shipped scene (scenes/**/*.json) is valid, and each scene of a list of
edits of a good scene is judged by the schema as hairvk judges it (hairvk
render exits 0 for the valid ones, 2 for the others), so the schema can
neither reject a scene hairvk renders nor accept one of these mistakes.

usage: check_scene_schema.py SCHEMA SCENES_DIR HAIRVK
Needs python3-jsonschema (Debian), which tools/install-deps.sh installs."""
import copy
import glob
import json
import os
import subprocess
import sys
import tempfile

try:
    import jsonschema
except ImportError:
    sys.exit("check_scene_schema.py: needs the Python module jsonschema (Debian: python3-jsonschema)")


def strip_comments(text):
    """The JSON text without // and /* */ comments (hairvk allows them)."""
    out, i, in_string = [], 0, False
    while i < len(text):
        c = text[i]
        if in_string:
            out.append(c)
            if c == "\\":
                out.append(text[i + 1])
                i += 1
            elif c == '"':
                in_string = False
        elif c == '"':
            in_string = True
            out.append(c)
        elif text.startswith("//", i):
            i = text.find("\n", i)
            if i < 0:
                break
            continue
        elif text.startswith("/*", i):
            i = text.index("*/", i) + 2
            continue
        else:
            out.append(c)
        i += 1
    return "".join(out)


def set_field(scene, path, value):
    *parents, last = path
    for key in parents:
        scene = scene[key]
    if value is DELETE:
        del scene[last]
    else:
        scene[last] = value


DELETE = object()

# A small groom on the fur ball's core sphere (radius 0.8).
GROOM = {"type": "groom", "scalp": {"ellipsoid": {"radii": [0.8, 0.8, 0.8]}}, "strands": 50, "points_per_strand": 6,
         "length": 0.4, "clumps": {"count": 5, "radius": 0.2, "strength": 0.5}}

# (name, [(path, value), ...], valid): edits of scenes/furball.json.
EDITS = [
    ("unchanged", [], True),
    ("schema_named", [(("$schema",), "../docs/scene.schema.json")], True),
    ("principled_hair", [(("materials", "ginger"), {"type": "principled_hair", "parametrization": "melanin",
                                                     "melanin": 0.5, "random_roughness": 0.2})], True),
    ("use_strand_color_with_color_false", [(("materials", "ginger", "use_strand_color"), False)], True),
    ("matrix_transform", [(("objects", 0, "transform"), {"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]})], True),
    ("filter_object", [(("film", "filter"), {"type": "gaussian", "width": 2})], True),
    ("sun", [(("lights", 1), {"type": "directional", "direction": [0, 1, 0], "irradiance": [1, 1, 1],
                              "angular_diameter_deg": 0.53})], True),
    ("unknown_camera_field", [(("camera", "fov"), 30)], False),
    ("unknown_top_level_field", [(("lihgts",), [])], False),
    ("missing_camera", [(("camera",), DELETE)], False),
    ("spp_zero", [(("film", "spp"), 0)], False),
    ("spp_string", [(("film", "spp"), "16")], False),
    ("resolution_zero", [(("camera", "resolution"), [0, 64])], False),
    ("filter_typo", [(("film", "filter"), "blackman_harris")], False),
    ("light_type_spot", [(("lights", 1, "type"), "spot")], False),
    ("sphere_light_irradiance", [(("lights", 1, "irradiance"), [1, 1, 1])], False),
    ("radiance_1e300", [(("lights", 1, "radiance"), [1e300, 1, 1])], False),
    ("environment_radiance_and_map", [(("lights", 0, "map"), "sky.exr")], False),
    ("two_absorptions", [(("materials", "ginger", "sigma_a"), [1, 1, 1])], False),
    ("use_strand_color_beside_color", [(("materials", "ginger", "use_strand_color"), True)], False),
    ("beta_m_out_of_range", [(("materials", "ginger", "beta_m"), 2)], False),
    ("reflectance_above_one", [(("materials", "skin", "reflectance"), [0.5, 1.5, 0.5])], False),
    ("file_and_generator", [(("objects", 0, "file"), "x.hair")], False),
    ("strands_zero", [(("objects", 0, "generator", "strands"), 0)], False),
    ("generator_field_typo", [(("objects", 0, "generator", "strand"), 4)], False),
    ("sphere_without_radius", [(("objects", 1, "radius"), DELETE)], False),
    ("groom", [(("objects", 0, "generator"), GROOM)], True),
    ("groom_stiffness_range", [(("objects", 0, "generator"), dict(GROOM, stiffness=1.5))], False),
    ("groom_field_typo", [(("objects", 0, "generator"), dict(GROOM, stifness=0.5))], False),
    ("groom_two_scalps", [(("objects", 0, "generator"), dict(GROOM, scalp={"mesh": "floor.obj", "ellipsoid": {"radii": [1, 1, 1]}}))], False),
    ("groom_without_scalp", [(("objects", 0, "generator"), {"type": "groom"})], False),
    ("groom_curl_without_frequency", [(("objects", 0, "generator"), dict(GROOM, curl={"radius": 0.1}))], False),
    ("groom_huge_length", [(("objects", 0, "generator"), dict(GROOM, length=1e30))], False),
]


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    schema_path, scenes_dir, hairvk = sys.argv[1:]
    with open(schema_path) as f:
        schema = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    failures = []

    shipped = sorted(glob.glob(os.path.join(scenes_dir, "**", "*.json"), recursive=True))
    if not shipped:
        failures.append(f"no scenes under {scenes_dir}")
    for path in shipped:
        with open(path) as f:
            errors = list(validator.iter_errors(json.loads(strip_comments(f.read()))))
        for e in errors:
            failures.append(f"{path}: {'/'.join(map(str, e.absolute_path))}: {e.message}")
        print(f"{path}: {'valid' if not errors else 'INVALID'}")

    with open(os.path.join(scenes_dir, "furball.json")) as f:
        base = json.load(f)
    with tempfile.TemporaryDirectory() as tmp:
        for name, edits, valid in EDITS:
            scene = copy.deepcopy(base)
            for path, value in edits:
                set_field(scene, path, value)
            schema_valid = validator.is_valid(scene)
            scene_path = os.path.join(tmp, name + ".json")
            with open(scene_path, "w") as f:
                json.dump(scene, f)
            run = subprocess.run([hairvk, "render", scene_path, "-o", os.path.join(tmp, "out.exr"), "--res", "2x2",
                                  "--spp", "1"], capture_output=True, text=True, timeout=120)
            hairvk_valid = run.returncode == 0
            verdict = "valid" if valid else "invalid"
            print(f"{name}: expected {verdict}; schema {'valid' if schema_valid else 'invalid'}, "
                  f"hairvk exit {run.returncode}")
            if schema_valid != valid:
                failures.append(f"{name}: the schema judges it {'valid' if schema_valid else 'invalid'}, expected {verdict}")
            if hairvk_valid != valid or run.returncode not in (0, 2):
                failures.append(f"{name}: hairvk render exits {run.returncode}, expected {0 if valid else 2}: "
                                f"{run.stderr.strip()}")
    for failure in failures:
        print("FAIL:", failure)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
