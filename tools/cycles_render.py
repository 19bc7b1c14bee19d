"""Render a hairvk scene file in Blender's Cycles.

    blender -b --factory-startup -P tools/cycles_render.py -- SCENE.json -o OUT.exr
            [--spp N] [--seed S] [--res WxH] [--threads N] [--max-depth N] [--save-blend F.blend]
            [--world-sampling auto|none]

Builds in Cycles what the scene file (docs/scene-format.md) describes: the
pinhole camera, the hair of `.hair` files as Blender hair curves (the same
points and radii, through the object's transform), spheres and OBJ meshes,
directional, sphere and environment lights, and the materials:
`principled_hair` as Blender's Principled Hair BSDF with the same inputs,
`hair` (pbrt-v3's parameters) as a Principled Hair BSDF by absorption
coefficient, `diffuse` as a Diffuse BSDF. The image is linear RGBA
OpenEXR (float); alpha is the camera's coverage of geometry (the film is
transparent; the world still lights the scene), so tools/compare_renders.py
can take the hair pixels from it. `--spp`, `--seed` and `--res` override the
scene's film and camera as hairvk's flags do; a value given neither way
takes hairvk's default. Generated hair (`generator`) is refused: write it to
a `.hair` file first.

Conventions that make the two renderers see the same scene:
- Film: the scene's pixel filter (`film.filter`: box, gaussian or
  blackman-harris and its width; hairvk's default, as Cycles',
  Blackman-Harris 1.5) as Cycles' filter of that name and width (the
  widths mean the same in both),
  Standard view transform, no clamping, no glossy filter, caustics on,
  light sampling threshold 0: nothing hairvk does not do either.
- Bounces: max_depth D (scattering events) as D - 1 of Cycles' bounces (it
  counts those after the first hit) for every kind; Russian roulette from
  rr_start as Cycles' min bounces ("min_light_bounces"); `--max-depth` is
  hairvk's D too.
- Hair: Cycles' 3D curves; `catmull-rom` curves as Catmull-Rom splines,
  `linear` as poly curves (Blender 3.4 renders both as Catmull-Rom).
- A sphere light of radius r and radiance L is a point light of that radius
  with power 4 pi^2 r^2 L, which Cycles spreads as that radiance.
- Environment maps (EXR or Radiance HDR) are a Background of an
  Environment Texture (closest texel, as hairvk's are constant) whose
  lookup a Mapping node rotates so that Cycles finds the texel hairvk does
  (HAIRVK_MAP_TO_CYCLES_MAP and the light's rotation_deg / transform);
  constant environments carry over as they are.

Axes: the scene is carried over as it is (x, y, z unchanged); hairvk scenes
have no fixed up axis.
"""

import argparse
import json
import math
import os
import sys

import bpy
import mathutils

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hair_io  # noqa: E402


def fail(message):
    print("cycles_render.py: error: " + message, file=sys.stderr)
    sys.exit(2)


def arguments():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="cycles_render.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("scene")
    parser.add_argument("-o", "--output", required=True, help="an .exr file")
    parser.add_argument("--spp", type=int)
    parser.add_argument("--seed", type=int)
    parser.add_argument("--res", help="WxH")
    parser.add_argument("--threads", type=int, default=0, help="0: all cores")
    parser.add_argument("--max-depth", type=int)
    parser.add_argument("--save-blend", help="also save the built scene as a .blend file")
    parser.add_argument("--world-sampling", choices=("auto", "none"), default="auto",
                        help="none: the world (environment) is not light-sampled, so only BSDF-sampled rays reach it "
                             "(Cycles' world Sampling 'None'; for checking Cycles' estimators against each other)")
    return parser.parse_args(argv)


# -- scene pieces -------------------------------------------------------------

def matrix_of(transform):
    """hairvk's transform object as a Blender matrix (translate * rotate * scale)."""
    if not transform:
        return mathutils.Matrix.Identity(4)
    if "matrix" in transform:
        m = transform["matrix"]
        return mathutils.Matrix([m[0:4], m[4:8], m[8:12], m[12:16]])
    t = mathutils.Matrix.Translation(transform.get("translate", [0, 0, 0]))
    r = mathutils.Matrix.Identity(4)
    if "rotate" in transform:
        rot = transform["rotate"]
        r = mathutils.Matrix.Rotation(math.radians(rot["angle_deg"]), 4, mathutils.Vector(rot["axis"]).normalized())
    s = transform.get("scale", 1)
    s = [s, s, s] if isinstance(s, (int, float)) else s
    scale = mathutils.Matrix.Diagonal((s[0], s[1], s[2], 1))
    return t @ r @ scale


def principled_hair_node(nodes, values):
    node = nodes.new("ShaderNodeBsdfHairPrincipled")
    parametrization = values.get("parametrization", "color")
    node.parametrization = {"melanin": "MELANIN", "absorption": "ABSORPTION", "color": "COLOR"}[parametrization]
    inputs = node.inputs
    vector = lambda v: (v[0], v[1], v[2], 1.0)
    for key, socket, convert in (
            ("color", "Color", vector), ("melanin", "Melanin", float), ("melanin_redness", "Melanin Redness", float),
            ("tint", "Tint", vector), ("absorption_coefficient", "Absorption Coefficient", tuple),
            ("roughness", "Roughness", float), ("radial_roughness", "Radial Roughness", float),
            ("coat", "Coat", float), ("ior", "IOR", float), ("random_color", "Random Color", float),
            ("random_roughness", "Random Roughness", float)):
        if key in values:
            inputs[socket].default_value = convert(values[key])
    inputs["Offset"].default_value = math.radians(values.get("offset_deg", 2.0))
    return node


def pbrt_hair_as_principled(values):
    """hairvk's `hair` material as Principled Hair inputs by absorption coefficient."""
    if "sigma_a" in values:
        sigma = values["sigma_a"]
    elif "melanin" in values:  # Chiang et al. 2016 eq. 9, as hairvk's `hair`
        e = values["melanin"].get("eumelanin", 0)
        p = values["melanin"].get("pheomelanin", 0)
        sigma = [e * a + p * b for a, b in zip((0.419, 0.697, 1.37), (0.187, 0.4, 1.05))]
    else:
        b = values.get("beta_n", 0.3)
        d = 5.969 - 0.215 * b + 2.532 * b ** 2 - 10.73 * b ** 3 + 5.574 * b ** 4 + 0.245 * b ** 5
        sigma = [(math.log(c) / d) ** 2 for c in values["color"]]
    if values.get("use_strand_color"):
        fail("use_strand_color is not carried over to Cycles")
    # Cycles' offset tilts the other way from hairvk's alpha (docs/materials.md).
    return {"parametrization": "absorption", "absorption_coefficient": sigma,
            "roughness": values.get("beta_m", 0.3), "radial_roughness": values.get("beta_n", 0.3),
            "ior": values.get("eta", 1.55), "offset_deg": -values.get("alpha_deg", 2.0)}


def make_material(name, values):
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    nodes = material.node_tree.nodes
    nodes.clear()
    output = nodes.new("ShaderNodeOutputMaterial")
    kind = values["type"]
    if kind == "diffuse":
        bsdf = nodes.new("ShaderNodeBsdfDiffuse")
        r = values.get("reflectance", [0.5, 0.5, 0.5])
        bsdf.inputs["Color"].default_value = (r[0], r[1], r[2], 1.0)
    elif kind == "principled_hair":
        bsdf = principled_hair_node(nodes, values)
        if "random" in values:
            value = nodes.new("ShaderNodeValue")
            value.outputs[0].default_value = values["random"]
            material.node_tree.links.new(value.outputs[0], bsdf.inputs["Random"])
    elif kind == "hair":
        bsdf = principled_hair_node(nodes, pbrt_hair_as_principled(values))
    else:
        fail("materials." + name + ": unknown type " + kind)
    material.node_tree.links.new(bsdf.outputs[0], output.inputs["Surface"])
    return material


def hair_curves_geometry_nodes(name, points_object, material, catmull_rom):
    """Geometry nodes for a Curves object (what Cycles renders as hair) that
    turn `points_object`, a mesh of edges (one polyline per strand, point
    attribute "hair_radius"), into curves of those radii."""
    tree = bpy.data.node_groups.new(name, "GeometryNodeTree")
    nodes, links = tree.nodes, tree.links
    tree.inputs.new("NodeSocketGeometry", "Geometry")
    tree.outputs.new("NodeSocketGeometry", "Geometry")
    group_out = nodes.new("NodeGroupOutput")
    source = nodes.new("GeometryNodeObjectInfo")
    source.inputs["Object"].default_value = points_object
    to_curve = nodes.new("GeometryNodeMeshToCurve")
    spline_type = nodes.new("GeometryNodeCurveSplineType")
    spline_type.spline_type = "CATMULL_ROM" if catmull_rom else "POLY"
    radius = nodes.new("GeometryNodeSetCurveRadius")
    attribute = nodes.new("GeometryNodeInputNamedAttribute")
    attribute.data_type = "FLOAT"
    attribute.inputs["Name"].default_value = "hair_radius"
    set_material = nodes.new("GeometryNodeSetMaterial")
    set_material.inputs["Material"].default_value = material
    links.new(source.outputs["Geometry"], to_curve.inputs["Mesh"])
    links.new(to_curve.outputs["Curve"], spline_type.inputs["Curve"])
    links.new(spline_type.outputs["Curve"], radius.inputs["Curve"])
    # Named Attribute has an "Attribute" output per data type; take the float one.
    value = next(o for o in attribute.outputs if o.name == "Attribute" and o.type == "VALUE")
    links.new(value, radius.inputs["Radius"])
    links.new(radius.outputs["Curve"], set_material.inputs["Geometry"])
    links.new(set_material.outputs["Geometry"], group_out.inputs["Geometry"])
    return tree


def add_hair(index, desc, material, scene_dir):
    if "generator" in desc:
        fail("objects[%d]: generated hair is not carried over; write it to a .hair file first" % index)
    mode = desc.get("curve_mode", "linear")
    if mode == "bspline":
        fail("objects[%d]: curve_mode bspline has no Cycles counterpart here" % index)
    path = os.path.join(scene_dir, desc["file"])
    if not path.endswith(".hair"):
        fail("objects[%d]: only .hair files are carried over, not %s" % (index, desc["file"]))
    try:
        counts, positions, thickness, _ = hair_io.read_hair(path)
    except (hair_io.HairError, OSError) as e:
        fail(str(e))
    radii = [0.5 * t for t in thickness]
    m = matrix_of(desc.get("transform"))
    scale = abs(m.to_3x3().determinant()) ** (1.0 / 3.0) * desc.get("radius_scale", 1.0)
    points = [tuple(m @ mathutils.Vector(p)) for p in positions]
    radii = [desc["radius"]] * len(radii) if "radius" in desc else [r * scale for r in radii]
    edges, first = [], 0
    for count in counts:
        edges.extend((first + k, first + k + 1) for k in range(count - 1))
        first += count
    mesh = bpy.data.meshes.new("hair%d" % index)
    mesh.from_pydata(points, edges, [])
    attribute = mesh.attributes.new("hair_radius", "FLOAT", "POINT")
    attribute.data.foreach_set("value", radii)
    points_object = bpy.data.objects.new("hair%d points" % index, mesh)
    bpy.context.scene.collection.objects.link(points_object)
    points_object.hide_render = True
    # Blender 3.4 renders curves as hair only from a Curves object.
    curves = bpy.data.objects.new("hair%d" % index, bpy.data.hair_curves.new("hair%d" % index))
    bpy.context.scene.collection.objects.link(curves)
    modifier = curves.modifiers.new("hair curves", "NODES")
    modifier.node_group = hair_curves_geometry_nodes("hair%d" % index, points_object, material, mode != "linear")


def read_obj(path):
    positions, faces = [], []
    with open(path) as f:
        for line in f:
            words = line.split()
            if not words:
                continue
            if words[0] == "v":
                positions.append(tuple(float(x) for x in words[1:4]))
            elif words[0] == "f":
                corners = [int(w.split("/")[0]) for w in words[1:]]
                faces.append([c - 1 if c > 0 else len(positions) + c for c in corners])
    return positions, faces


def add_mesh(index, desc, material, scene_dir):
    positions, faces = read_obj(os.path.join(scene_dir, desc["file"]))
    m = matrix_of(desc.get("transform"))
    mesh = bpy.data.meshes.new("mesh%d" % index)
    mesh.from_pydata([tuple(m @ mathutils.Vector(p)) for p in positions], [], faces)
    mesh.materials.append(material)
    obj = bpy.data.objects.new("mesh%d" % index, mesh)
    bpy.context.scene.collection.objects.link(obj)


def add_sphere(index, desc, material):
    bpy.ops.mesh.primitive_uv_sphere_add(segments=128, ring_count=64, radius=desc["radius"],
                                         location=desc["center"])
    obj = bpy.context.active_object
    obj.name = "sphere%d" % index
    bpy.ops.object.shade_smooth()
    obj.data.materials.append(material)


def add_camera(desc, width, height):
    look = desc["look_at"]
    eye, target, up = (mathutils.Vector(look[k]) for k in ("eye", "target", "up"))
    forward = (target - eye).normalized()
    right = forward.cross(up).normalized()
    true_up = right.cross(forward)
    # Blender's camera looks down its -z with +y up.
    rotation = mathutils.Matrix((right, true_up, -forward)).transposed()
    data = bpy.data.cameras.new("camera")
    data.sensor_fit = "VERTICAL"
    data.angle_y = math.radians(desc.get("vfov_deg", 40))
    data.clip_start = 1e-4 * max(1.0, (target - eye).length)
    data.clip_end = 1e6
    camera = bpy.data.objects.new("camera", data)
    camera.matrix_world = mathutils.Matrix.Translation(eye) @ rotation.to_4x4()
    bpy.context.scene.collection.objects.link(camera)
    bpy.context.scene.camera = camera
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.resolution_percentage = 100


# hairvk looks a world direction up in its map's frame (the inverse of the
# light's rotation), then at column atan2(z, x) / 2 pi with +y up; Cycles
# looks a direction (a, b, c) up with +z up and the centre column at +x.
# (x, y, z) -> (-x, z, y), a rotation, takes hairvk's map frame to the one
# where Cycles finds the same texel (docs/scene-format.md, "Environment
# maps and Blender").
HAIRVK_MAP_TO_CYCLES_MAP = ((-1, 0, 0), (0, 0, 1), (0, 1, 0))


def environment_map_rotation(light):
    """The light's rotation (map directions to world ones) as hairvk reads it."""
    if "rotation_deg" in light:
        return mathutils.Matrix.Rotation(math.radians(light["rotation_deg"]), 3, "Y")
    if "transform" in light:
        t = light["transform"]
        flat = [x for row in t for x in row] if isinstance(t[0], list) else list(t)
        side = 3 if len(flat) == 9 else 4
        return mathutils.Matrix([flat[r * side:r * side + 3] for r in range(3)])
    return mathutils.Matrix.Identity(3)


def add_environment_map(light, nodes, links, background, scene_dir):
    texture = nodes.new("ShaderNodeTexEnvironment")
    texture.image = bpy.data.images.load(os.path.join(scene_dir, light["map"]))
    texture.image.colorspace_settings.name = "Linear"
    texture.interpolation = "Closest"  # hairvk's texels are constant
    texture.projection = "EQUIRECTANGULAR"
    coordinates = nodes.new("ShaderNodeTexCoord")
    mapping = nodes.new("ShaderNodeMapping")
    mapping.vector_type = "VECTOR"
    lookup = mathutils.Matrix(HAIRVK_MAP_TO_CYCLES_MAP) @ environment_map_rotation(light).transposed()
    mapping.inputs["Rotation"].default_value = lookup.to_euler("XYZ")
    links.new(coordinates.outputs["Generated"], mapping.inputs["Vector"])
    links.new(mapping.outputs["Vector"], texture.inputs["Vector"])
    scale = light.get("scale", 1)
    scale = [scale] * 3 if isinstance(scale, (int, float)) else scale
    multiply = nodes.new("ShaderNodeMixRGB")
    multiply.blend_type = "MULTIPLY"
    multiply.inputs["Fac"].default_value = 1
    multiply.inputs["Color2"].default_value = (scale[0], scale[1], scale[2], 1)
    links.new(texture.outputs["Color"], multiply.inputs["Color1"])
    links.new(multiply.outputs["Color"], background.inputs["Color"])
    background.inputs["Strength"].default_value = 1.0


def add_lights(lights, scene_dir):
    world = bpy.data.worlds.new("world")
    world.use_nodes = True
    nodes, links = world.node_tree.nodes, world.node_tree.links
    nodes.clear()
    background = nodes.new("ShaderNodeBackground")
    background.inputs["Color"].default_value = (0, 0, 0, 1)
    output = nodes.new("ShaderNodeOutputWorld")
    links.new(background.outputs[0], output.inputs["Surface"])
    bpy.context.scene.world = world
    for i, light in enumerate(lights):
        kind = light["type"]
        if kind == "directional":
            data = bpy.data.lights.new("sun%d" % i, "SUN")
            e = light["irradiance"]
            strength = max(e)
            data.color = [c / strength for c in e] if strength > 0 else (1, 1, 1)
            data.energy = strength
            data.angle = math.radians(light.get("angular_diameter_deg", 0))
            direction = mathutils.Vector(light["direction"]).normalized()
            obj = bpy.data.objects.new("sun%d" % i, data)
            # A sun shines down its -z: point -z away from `direction`.
            obj.rotation_euler = direction.to_track_quat("Z", "Y").to_euler()
        elif kind == "sphere":
            data = bpy.data.lights.new("sphere%d" % i, "POINT")
            radiance = light["radiance"]
            peak = max(radiance)
            data.color = [c / peak for c in radiance] if peak > 0 else (1, 1, 1)
            data.shadow_soft_size = light["radius"]
            data.energy = 4 * math.pi ** 2 * light["radius"] ** 2 * peak
            obj = bpy.data.objects.new("sphere%d" % i, data)
            obj.location = light["center"]
        elif kind == "environment":
            if "map" in light:
                add_environment_map(light, nodes, links, background, scene_dir)
                continue
            r = light["radiance"]
            background.inputs["Color"].default_value = (r[0], r[1], r[2], 1)
            background.inputs["Strength"].default_value = 1.0
            continue
        else:
            fail("lights[%d]: unknown type %s" % (i, kind))
        bpy.context.scene.collection.objects.link(obj)


def pixel_filter(film):
    """Cycles' filter type and width for the scene's film.filter (a name, or
    {"type", "width"}), with hairvk's defaults."""
    desc = film.get("filter", "blackman-harris")
    name = desc if isinstance(desc, str) else desc.get("type")
    types = {"box": "BOX", "gaussian": "GAUSSIAN", "blackman-harris": "BLACKMAN_HARRIS"}
    if name not in types:
        fail("film.filter: unknown pixel filter " + repr(name))
    width = 1.0 if name == "box" else 1.5
    if isinstance(desc, dict) and "width" in desc:
        width = float(desc["width"])
    return types[name], width


def configure_cycles(scene_desc, args, width, height):
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    cycles = scene.cycles
    cycles.device = "CPU"
    film = scene_desc.get("film", {})
    integrator = scene_desc.get("integrator", {})
    cycles.samples = args.spp or film.get("spp", 16)
    cycles.seed = args.seed if args.seed is not None else film.get("seed", 1)
    cycles.use_adaptive_sampling = False
    cycles.use_denoising = False
    cycles.pixel_filter_type, cycles.filter_width = pixel_filter(film)
    depth = args.max_depth if args.max_depth is not None else integrator.get("max_depth", 64)
    if depth < 1:
        fail("max_depth 0 (emitters only) has no Cycles counterpart")
    # hairvk counts scattering events, Cycles bounces after the first hit:
    # max_depth D is D - 1 bounces (measured: docs/materials.md).
    depth -= 1
    cycles.max_bounces = depth
    for name in ("diffuse_bounces", "glossy_bounces", "transmission_bounces", "volume_bounces",
                 "transparent_max_bounces"):
        setattr(cycles, name, depth)
    cycles.min_light_bounces = integrator.get("rr_start", 8)
    cycles.min_transparent_bounces = integrator.get("rr_start", 8)
    cycles.sample_clamp_direct = integrator.get("clamp", 0)
    cycles.sample_clamp_indirect = integrator.get("clamp", 0)
    cycles.blur_glossy = 0.0
    cycles.light_sampling_threshold = 0.0  # no light skipped for being dim: hairvk skips none
    cycles.caustics_reflective = True
    cycles.caustics_refractive = True
    scene.cycles_curves.shape = "THICK"
    scene.render.film_transparent = True
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0
    scene.view_settings.gamma = 1
    scene.render.threads_mode = "FIXED" if args.threads else "AUTO"
    if args.threads:
        scene.render.threads = args.threads
    settings = scene.render.image_settings
    settings.file_format = "OPEN_EXR"
    settings.color_mode = "RGBA"
    settings.color_depth = "32"
    settings.exr_codec = "ZIP"


def main():
    args = arguments()
    if not args.output.endswith(".exr"):
        fail("-o: expected an .exr file, got " + args.output)
    try:
        with open(args.scene) as f:
            desc = json.load(f)
    except (OSError, ValueError) as e:
        fail(args.scene + ": " + str(e))
    scene_dir = os.path.dirname(os.path.abspath(args.scene))
    bpy.ops.wm.read_factory_settings(use_empty=True)
    camera = desc["camera"]
    width, height = camera.get("resolution", [64, 64])
    if args.res:
        width, height = (int(x) for x in args.res.lower().split("x"))
    materials = {name: make_material(name, values) for name, values in desc.get("materials", {}).items()}
    for i, obj in enumerate(desc.get("objects", [])):
        material = materials[obj["material"]]
        if obj["type"] == "hair":
            add_hair(i, obj, material, scene_dir)
        elif obj["type"] == "mesh":
            add_mesh(i, obj, material, scene_dir)
        elif obj["type"] == "sphere":
            add_sphere(i, obj, material)
        else:
            fail("objects[%d]: unknown type %s" % (i, obj["type"]))
    add_camera(camera, width, height)
    add_lights(desc.get("lights", []), scene_dir)
    configure_cycles(desc, args, width, height)
    if args.world_sampling == "none":
        bpy.context.scene.world.cycles.sampling_method = "NONE"
    if args.save_blend:
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(args.save_blend))
    bpy.context.scene.render.filepath = os.path.abspath(args.output)
    bpy.ops.render.render(write_still=True)
    print("cycles_render.py: wrote " + args.output)


if __name__ == "__main__":
    main()
