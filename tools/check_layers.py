#!/usr/bin/env python3
"""Checks that no include in host/ or shaders/ runs up a layer.

host/ layers, lowest first (a file may include its own folder and any lower
layer; folders on one line are siblings that must not include each other):
    errors.h, math/        the C++ side of the shared math
    vk/                    Vulkan
    geometry/, shading/    hair geometry and the BVH; BSDF parameters and probe
    io/                    file formats
    render/                the renderers
    preview/               the window
    cmd/                   the executable's commands
shaders/: common/ < bsdf/, geometry/ < render/; the include lists at the top
(shared_*.glsl) may include any of these; kernels/ (entry points and their
bindings) may include anything. Shared math files include nothing but what
those rules allow. C++ includes shaders only through the include lists and
the records both sides declare once (*_records.glsl).

Usage: check_layers.py [ROOT]; prints each violation and exits 1 if any.
check_layers.py --self-test: checks that planted violations are found.
"""
import pathlib
import re
import sys

HOST_LAYERS = [["", "math"], ["vk"], ["geometry", "shading"], ["io"], ["render"], ["preview"], ["cmd"]]
SHADER_LAYERS = [["common"], ["bsdf", "geometry"], ["render"], [""], ["kernels"]]
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def rank(layers, folder):
    for level, names in enumerate(layers):
        if folder in names:
            return level
    return None


def folder_of(relative):
    parts = pathlib.PurePosixPath(relative).parts
    return parts[0] if len(parts) > 1 else ""


def check(root):
    problems = []
    for tree, layers, suffixes in (("host", HOST_LAYERS, (".h", ".cpp", ".inl")),
                                   ("shaders", SHADER_LAYERS, (".glsl", ".comp"))):
        base = root / tree
        for path in sorted(base.rglob("*")):
            if path.suffix not in suffixes:
                continue
            own = folder_of(path.relative_to(base).as_posix())
            own_rank = rank(layers, own)
            if own_rank is None:
                problems.append(f"{path.relative_to(root)}: folder '{own}' is in no layer of tools/check_layers.py")
                continue
            for name in INCLUDE.findall(path.read_text()):
                for other_tree, other_layers in (("host", HOST_LAYERS), ("shaders", SHADER_LAYERS)):
                    if (root / other_tree / name).is_file():
                        break
                else:
                    continue  # a generated header or a file beside the includer
                if other_tree != tree:
                    # C++ compiles the shared math through the include lists
                    # and the records files; shaders never include C++.
                    shared = name.startswith("shared_") or name.endswith("_records.glsl")
                    if tree == "shaders" or not shared:
                        problems.append(f"{path.relative_to(root)}: includes {other_tree}/{name} from {tree}/")
                    continue
                target = folder_of(name)
                target_rank = rank(layers, target)
                if target != own and (target_rank is None or target_rank >= own_rank):
                    problems.append(f"{path.relative_to(root)}: includes {tree}/{name}, "
                                    f"which is not below '{own or tree + '/'}'")
    return problems


def self_test():
    import tempfile
    planted = {
        "host/math/a.h": '#include "geometry/b.h"\n',          # up a layer
        "host/geometry/b.h": '#include "shading/c.h"\n',       # sideways
        "host/shading/c.h": '#include "math/a.h"\n',           # allowed
        "host/io/d.cpp": '#include "common/e.glsl"\n',         # C++ into a domain file
        "shaders/common/e.glsl": '#include "render/f.glsl"\n', # up a layer
        "shaders/render/f.glsl": '#include "bsdf/g.glsl"\n',   # allowed
        "shaders/bsdf/g.glsl": "",
        "shaders/shared_h.glsl": '#include "render/f.glsl"\n', # allowed: a list
        "host/cmd/i.cpp": '#include "shared_h.glsl"\n',        # allowed: a list
        "shaders/render/j_records.glsl": "",
        "host/math/k.h": '#include "render/j_records.glsl"\n', # allowed: records
    }
    with tempfile.TemporaryDirectory() as directory:
        root = pathlib.Path(directory)
        for name, text in planted.items():
            (root / name).parent.mkdir(parents=True, exist_ok=True)
            (root / name).write_text(text)
        found = sorted(problem.split(":")[0] for problem in check(root))
    expected = ["host/geometry/b.h", "host/io/d.cpp", "host/math/a.h", "shaders/common/e.glsl"]
    if found != expected:
        print(f"self-test: found violations in {found}, expected {expected}")
        return 1
    return 0


if __name__ == "__main__":
    if sys.argv[1:] == ["--self-test"]:
        sys.exit(self_test())
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    found = check(root)
    for problem in found:
        print(problem)
    sys.exit(1 if found else 0)
