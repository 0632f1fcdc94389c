#!/usr/bin/env python3
"""Write vkskel's test scenes as self-contained glTF 2.0 files.

Usage: python3 scenes/generate.py [OUTPUT_DIR]    (default: the folder of this file)

Python 3 standard library only; the output is deterministic (same bytes on every run).
Conventions (docs DESIGN.md section 3): meters, +Y up, cameras look down their local -Z,
counter-clockwise front faces whose stored normals agree with the winding, emission one-sided.

Rooms are closed shells with thick walls: the interior is a union of axis-aligned boxes, the
wall is that union grown by WALL (a box dilation) minus the interior, and the mesh is the
boundary of the wall solid, built on one tensor-product grid so that faces share whole edges
(watertight, no T-junctions). Its inner faces point into the rooms, its outer faces away.
"""

import base64
import json
import math
import os
import struct
import sys

WALL = 0.2  # wall, floor and ceiling thickness of the closed rooms (m)
LIGHT_GAP = 0.001  # emitters hang this far below the ceiling (m)

# --- small vector helpers -------------------------------------------------------------------


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def normalize(a):
    return scale(a, 1.0 / math.sqrt(dot(a, a)))


def unit(axis, sign=1.0):
    v = [0.0, 0.0, 0.0]
    v[axis] = sign
    return tuple(v)


def rotate_y(p, angle):
    c, s = math.cos(angle), math.sin(angle)
    return (c * p[0] + s * p[2], p[1], -s * p[0] + c * p[2])


# --- geometry --------------------------------------------------------------------------------


class Geometry:
    """Triangles with per-vertex positions and normals (flat faces duplicate their vertices)."""

    def __init__(self):
        self.positions = []
        self.normals = []
        self.indices = []

    def polygon(self, points, normal):
        """A planar convex polygon, counter-clockwise seen from the side `normal` points to."""
        base = len(self.positions)
        self.positions.extend(points)
        self.normals.extend([normal] * len(points))
        for i in range(1, len(points) - 1):
            self.indices.extend((base, base + i, base + i + 1))

    def quad(self, corner, a, b):
        """Parallelogram corner, corner+a, corner+a+b, corner+b; its front side is a x b."""
        points = [corner, add(corner, a), add(add(corner, a), b), add(corner, b)]
        self.polygon(points, normalize(cross(a, b)))

    def flat_triangle(self, p0, p1, p2):
        self.polygon([p0, p1, p2], normalize(cross(sub(p1, p0), sub(p2, p0))))

    def triangle_count(self):
        return len(self.indices) // 3


def box_faces(geometry, lo, hi, transform=lambda p: p, rotate=lambda n: n):
    """A closed box with outward normals; `transform` maps points, `rotate` maps normals."""
    size = sub(hi, lo)
    for k in range(3):
        i, j = (k + 1) % 3, (k + 2) % 3
        for sign in (-1.0, 1.0):
            corner = list(lo)
            if sign > 0:
                corner[k] = hi[k]
            a, b = scale(unit(i), size[i]), scale(unit(j), size[j])
            if sign < 0:
                a, b = b, a
            c0 = tuple(corner)
            pts = [c0, add(c0, a), add(add(c0, a), b), add(c0, b)]
            geometry.polygon([transform(p) for p in pts], rotate(unit(k, sign)))


def rotated_box(geometry, lo, hi, pivot, angle):
    """Box [lo, hi] turned by `angle` (radians, right-handed) about the vertical line at pivot."""

    def transform(p):
        q = rotate_y(sub(p, pivot), angle)
        return add(q, pivot)

    box_faces(geometry, lo, hi, transform, lambda n: rotate_y(n, angle))


def room_shell(interior_boxes, thickness, material_of):
    """Closed thick-walled shell around a union of boxes; returns {material: Geometry}.

    material_of(center, normal, inner) picks the material of one grid face; inner is True for
    faces that bound the rooms (normal into the room), False for the outside of the shell.
    """
    coords = []
    for axis in range(3):
        values = set()
        for lo, hi in interior_boxes:
            values.update((lo[axis] - thickness, lo[axis], hi[axis], hi[axis] + thickness))
        coords.append(sorted(round(v, 9) for v in values))
    counts = [len(c) - 1 for c in coords]

    def center(cell):
        return tuple(0.5 * (coords[a][cell[a]] + coords[a][cell[a] + 1]) for a in range(3))

    def inside(p, lo, hi, grow):
        return all(lo[a] - grow < p[a] < hi[a] + grow for a in range(3))

    def kind(cell):  # 0 outside, 1 wall, 2 interior
        if any(cell[a] < 0 or cell[a] >= counts[a] for a in range(3)):
            return 0
        p = center(cell)
        if any(inside(p, lo, hi, 0.0) for lo, hi in interior_boxes):
            return 2
        if any(inside(p, lo, hi, thickness) for lo, hi in interior_boxes):
            return 1
        return 0

    parts = {}
    for cx in range(-1, counts[0]):
        for cy in range(-1, counts[1]):
            for cz in range(-1, counts[2]):
                cell = (cx, cy, cz)
                for k in range(3):
                    other = list(cell)
                    other[k] += 1
                    ka, kb = kind(cell), kind(tuple(other))
                    if ka == kb or 1 not in (ka, kb):
                        continue
                    if ka == 0 and kb == 2 or ka == 2 and kb == 0:
                        raise ValueError("room interior touches the outside")
                    # The face lies between cell and other; it faces away from the wall cell.
                    sign = 1.0 if ka == 1 else -1.0
                    inner = 2 in (ka, kb)
                    ref = cell  # cell and other share their i, j extents
                    i, j = (k + 1) % 3, (k + 2) % 3
                    corner = [0.0, 0.0, 0.0]
                    corner[k] = coords[k][cell[k] + 1]
                    corner[i] = coords[i][ref[i]]
                    corner[j] = coords[j][ref[j]]
                    di = coords[i][ref[i] + 1] - coords[i][ref[i]]
                    dj = coords[j][ref[j] + 1] - coords[j][ref[j]]
                    a, b = scale(unit(i), di), scale(unit(j), dj)
                    if sign < 0:
                        a, b = b, a
                    normal = unit(k, sign)
                    mid = add(tuple(corner), scale(add(a, b), 0.5))
                    material = material_of(mid, normal, inner)
                    parts.setdefault(material, Geometry()).quad(tuple(corner), a, b)
    return parts


def ceiling_light(geometry, x0, x1, z0, z1, y):
    """A rectangle at height y facing down (-Y)."""
    geometry.quad((x0, y, z0), (x1 - x0, 0.0, 0.0), (0.0, 0.0, z1 - z0))


def uv_sphere(segments, rings):
    """Unit sphere at the origin, smooth normals, counter-clockwise seen from outside."""
    g = Geometry()
    for r in range(rings + 1):
        theta = math.pi * r / rings
        for s in range(segments + 1):
            phi = 2.0 * math.pi * s / segments
            n = (math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi))
            g.positions.append(n)
            g.normals.append(n)
    row = segments + 1
    for r in range(rings):
        for s in range(segments):
            a, b = r * row + s, r * row + s + 1
            c, d = (r + 1) * row + s, (r + 1) * row + s + 1
            if r > 0:
                g.indices.extend((a, c, b))
            if r < rings - 1:
                g.indices.extend((b, c, d))
    return g


# --- materials -------------------------------------------------------------------------------


def lambert(name, rgb):
    """Pure Lambertian dielectric: KHR_materials_specular with specularFactor 0."""
    return {
        "name": name,
        "pbrMetallicRoughness": {"baseColorFactor": list(rgb) + [1.0], "metallicFactor": 0.0,
                                 "roughnessFactor": 1.0},
        "extensions": {"KHR_materials_specular": {"specularFactor": 0.0}},
    }


def metal(name, rgb, roughness):
    return {
        "name": name,
        "pbrMetallicRoughness": {"baseColorFactor": list(rgb) + [1.0], "metallicFactor": 1.0,
                                 "roughnessFactor": roughness},
    }


def plastic(name, rgb, roughness):
    """glTF default dielectric: Lambert base plus a GGX coat with F0 = 0.04."""
    return {
        "name": name,
        "pbrMetallicRoughness": {"baseColorFactor": list(rgb) + [1.0], "metallicFactor": 0.0,
                                 "roughnessFactor": roughness},
        "extensions": {"KHR_materials_specular": {"specularFactor": 1.0}},
    }


def emitter(name, radiance):
    """Black, non-reflecting, emitting `radiance` (W/m^2/sr per channel) from its front face."""
    strength = max(radiance)
    material = lambert(name, (0.0, 0.0, 0.0))
    material["emissiveFactor"] = [round(c / strength, 6) for c in radiance]
    material["extensions"]["KHR_materials_emissive_strength"] = {"emissiveStrength": strength}
    return material


# --- cameras ---------------------------------------------------------------------------------


def look_at_quaternion(eye, target, up=(0.0, 1.0, 0.0)):
    """Rotation (x, y, z, w) that turns local -Z toward target and keeps local +Y upward."""
    z = normalize(sub(eye, target))
    x = normalize(cross(up, z))
    y = cross(z, x)
    m00, m01, m02 = x[0], y[0], z[0]
    m10, m11, m12 = x[1], y[1], z[1]
    m20, m21, m22 = x[2], y[2], z[2]
    trace = m00 + m11 + m22
    if trace > 0.0:
        s = 0.5 / math.sqrt(trace + 1.0)
        q = ((m21 - m12) * s, (m02 - m20) * s, (m10 - m01) * s, 0.25 / s)
    elif m00 > m11 and m00 > m22:
        s = 2.0 * math.sqrt(1.0 + m00 - m11 - m22)
        q = (0.25 * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s)
    elif m11 > m22:
        s = 2.0 * math.sqrt(1.0 + m11 - m00 - m22)
        q = ((m01 + m10) / s, 0.25 * s, (m12 + m21) / s, (m02 - m20) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + m22 - m00 - m11)
        q = ((m02 + m20) / s, (m12 + m21) / s, 0.25 * s, (m10 - m01) / s)
    q = normalize4(q)
    return [round(c, 7) for c in q]


def normalize4(q):
    n = math.sqrt(sum(c * c for c in q))
    return tuple(c / n for c in q)


# --- glTF writer -----------------------------------------------------------------------------


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


class GltfWriter:
    def __init__(self):
        self.blob = bytearray()
        self.doc = {
            "asset": {"version": "2.0", "generator": "vkskel scenes/generate.py"},
            "scene": 0,
            "scenes": [{"name": "Scene", "nodes": []}],
            "nodes": [], "meshes": [], "materials": [], "cameras": [],
            "accessors": [], "bufferViews": [], "buffers": [],
        }
        self.material_index = {}
        self.geometry_accessors = {}
        self.triangles = 0

    def material(self, definition):
        name = definition["name"]
        if name not in self.material_index:
            self.material_index[name] = len(self.doc["materials"])
            self.doc["materials"].append(definition)
        return self.material_index[name]

    def _view(self, data, target):
        while len(self.blob) % 4:
            self.blob.append(0)
        view = {"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(data),
                "target": target}
        self.blob.extend(data)
        self.doc["bufferViews"].append(view)
        return len(self.doc["bufferViews"]) - 1

    def _accessor(self, accessor):
        self.doc["accessors"].append(accessor)
        return len(self.doc["accessors"]) - 1

    def _vec3(self, values, with_bounds):
        flat = [f32(round(c, 7)) for v in values for c in v]
        data = struct.pack("<%df" % len(flat), *flat)
        accessor = {"bufferView": self._view(data, 34962), "componentType": 5126,
                    "count": len(values), "type": "VEC3"}
        if with_bounds:
            accessor["min"] = [min(flat[a::3]) for a in range(3)]
            accessor["max"] = [max(flat[a::3]) for a in range(3)]
        return self._accessor(accessor)

    def _geometry(self, g):
        key = id(g)
        if key not in self.geometry_accessors:
            unit_normals = [normalize(n) for n in g.normals]
            position = self._vec3(g.positions, True)
            normal = self._vec3(unit_normals, False)
            data = struct.pack("<%dI" % len(g.indices), *g.indices)
            indices = self._accessor({"bufferView": self._view(data, 34963),
                                      "componentType": 5125, "count": len(g.indices),
                                      "type": "SCALAR"})
            self.geometry_accessors[key] = (position, normal, indices, g)
        return self.geometry_accessors[key][:3]

    def mesh(self, name, parts, translation=None, scale_=None):
        """A node holding one mesh; parts is a list of (material definition, Geometry)."""
        primitives = []
        for material, g in parts:
            position, normal, indices = self._geometry(g)
            primitives.append({"attributes": {"POSITION": position, "NORMAL": normal},
                               "indices": indices, "material": self.material(material),
                               "mode": 4})
            self.triangles += g.triangle_count()
        self.doc["meshes"].append({"name": name, "primitives": primitives})
        node = {"name": name, "mesh": len(self.doc["meshes"]) - 1}
        if translation is not None:
            node["translation"] = [round(c, 7) for c in translation]
        if scale_ is not None:
            node["scale"] = [round(c, 7) for c in scale_]
        self._node(node)

    def camera(self, name, eye, target, yfov, aspect=1.0, rotation=None):
        self.doc["cameras"].append({"name": name, "type": "perspective",
                                    "perspective": {"aspectRatio": aspect,
                                                    "yfov": round(yfov, 6), "znear": 0.01}})
        node = {"name": name, "camera": len(self.doc["cameras"]) - 1,
                "translation": [round(c, 7) for c in eye],
                "rotation": rotation if rotation is not None else look_at_quaternion(eye, target)}
        self._node(node)

    def _node(self, node):
        self.doc["nodes"].append(node)
        self.doc["scenes"][0]["nodes"].append(len(self.doc["nodes"]) - 1)

    def write(self, path):
        used = sorted({ext for m in self.doc["materials"] for ext in m.get("extensions", {})})
        if used:
            self.doc["extensionsUsed"] = used
        uri = "data:application/octet-stream;base64," + base64.b64encode(bytes(self.blob)).decode()
        self.doc["buffers"] = [{"byteLength": len(self.blob), "uri": uri}]
        with open(path, "w", encoding="utf-8", newline="\n") as out:
            json.dump(self.doc, out, indent=1)
            out.write("\n")
        return self.triangles


# --- scenes ----------------------------------------------------------------------------------

WHITE = (0.75, 0.75, 0.75)
FLOOR = (0.45, 0.36, 0.28)
CEILING = (0.8, 0.8, 0.8)


def shell_materials(wall, floor, ceiling):
    def material_of(center, normal, inner):
        if inner and normal[1] > 0.5:
            return floor
        if inner and normal[1] < -0.5:
            return ceiling
        return wall

    return material_of


def add_shell(writer, name, interior_boxes, wall, floor, ceiling):
    parts = room_shell(interior_boxes, WALL, shell_materials(wall["name"], floor["name"],
                                                             ceiling["name"]))
    by_name = {m["name"]: m for m in (wall, floor, ceiling)}
    writer.mesh(name, [(by_name[n], parts[n]) for n in sorted(parts)])


def cornell_box(path):
    """The original Cornell box (measured data, mm -> m), camera at (278, 273, -800) mm."""
    mm = 0.001
    w = GltfWriter()
    white = lambert("white", (0.725, 0.71, 0.68))
    red = lambert("red", (0.63, 0.065, 0.05))
    green = lambert("green", (0.14, 0.45, 0.091))
    inside = (278.0, 274.4, 279.6)

    def wall(points):
        """A measured quad (possibly non-planar) as two flat triangles facing the inside."""
        g = Geometry()
        p = [scale(q, mm) for q in points]
        for tri in ((p[0], p[1], p[2]), (p[0], p[2], p[3])):
            n = cross(sub(tri[1], tri[0]), sub(tri[2], tri[0]))
            if dot(n, sub(scale(inside, mm), tri[0])) < 0:
                tri = (tri[0], tri[2], tri[1])
            g.flat_triangle(*tri)
        return g

    def block(top):
        """A block standing on the floor, from its measured top quad; outward faces, no bottom."""
        g = Geometry()
        p = [scale(q, mm) for q in top]
        if cross(sub(p[1], p[0]), sub(p[2], p[0]))[1] < 0:
            p.reverse()
        g.polygon(p, normalize(cross(sub(p[1], p[0]), sub(p[2], p[0]))))
        for a, b in zip(p, p[1:] + p[:1]):
            a0, b0 = (a[0], 0.0, a[2]), (b[0], 0.0, b[2])
            g.polygon([a0, b0, b, a], normalize(cross(sub(b0, a0), sub(a, a0))))
        return g

    w.mesh("floor", [(white, wall([(552.8, 0, 0), (0, 0, 0), (0, 0, 559.2), (549.6, 0, 559.2)]))])
    w.mesh("ceiling", [(white, wall([(556, 548.8, 0), (556, 548.8, 559.2), (0, 548.8, 559.2),
                                     (0, 548.8, 0)]))])
    w.mesh("back_wall", [(white, wall([(549.6, 0, 559.2), (0, 0, 559.2), (0, 548.8, 559.2),
                                       (556, 548.8, 559.2)]))])
    w.mesh("green_wall", [(green, wall([(0, 0, 559.2), (0, 0, 0), (0, 548.8, 0),
                                        (0, 548.8, 559.2)]))])
    w.mesh("red_wall", [(red, wall([(552.8, 0, 0), (549.6, 0, 559.2), (556, 548.8, 559.2),
                                    (556, 548.8, 0)]))])
    w.mesh("short_block", [(white, block([(130, 165, 65), (82, 165, 225), (240, 165, 272),
                                          (290, 165, 114)]))])
    w.mesh("tall_block", [(white, block([(423, 330, 247), (265, 330, 296), (314, 330, 456),
                                         (472, 330, 406)]))])
    light = Geometry()
    ceiling_light(light, 0.213, 0.343, 0.227, 0.332, 0.5488 - LIGHT_GAP)
    w.mesh("light", [(emitter("light", (17.0, 12.0, 4.0)), light)])
    # 35 mm lens on a 25 mm film: yfov = 2 atan(12.5 / 35); turned 180 degrees to look down +Z.
    w.camera("Camera", (0.278, 0.273, -0.8), None, 2.0 * math.atan(12.5 / 35.0),
             rotation=[0.0, 1.0, 0.0, 0.0])
    return w.write(path)


# Door scene: near room z in [0, 4] (camera), dividing wall z in [-0.2, 0], far room beyond.
DOOR_X0, DOOR_X1, DOOR_H = 1.6, 2.5, 2.1
DOOR_ANGLE = math.radians(25.0)
ROOM_H = 2.5


def door_scene(path):
    w = GltfWriter()
    wall_m = lambert("wall", WHITE)
    floor_m = lambert("floor", FLOOR)
    ceiling_m = lambert("ceiling", CEILING)
    near = ((0.0, 0.0, 0.0), (4.0, ROOM_H, 4.0))
    far = ((0.0, 0.0, -4.2), (4.0, ROOM_H, -WALL))
    doorway = ((DOOR_X0, 0.0, -WALL), (DOOR_X1, DOOR_H, 0.0))
    add_shell(w, "rooms", [near, far, doorway], wall_m, floor_m, ceiling_m)

    # Door panel, hinged at the near face of the -X jamb, opened into the near room. Its hinge
    # end reaches 3 cm into the jamb and its foot 1 cm into the floor, so nothing leaks there.
    panel = Geometry()
    hinge = (DOOR_X0, 0.0, 0.0)
    rotated_box(panel, (DOOR_X0 - 0.03, -0.01, -0.04), (DOOR_X1 - 0.005, DOOR_H - 0.01, 0.0),
                hinge, -DOOR_ANGLE)  # negative: the free edge swings toward +Z
    w.mesh("door", [(lambert("door", (0.55, 0.4, 0.3)), panel)])

    crates = Geometry()
    rotated_box(crates, (0.5, 0.0, 1.6), (1.3, 0.7, 2.4), (0.9, 0.0, 2.0), math.radians(15.0))
    rotated_box(crates, (0.6, 0.0, -3.4), (1.6, 0.9, -2.4), (1.1, 0.0, -2.9), math.radians(-10.0))
    w.mesh("crates", [(lambert("crate", (0.6, 0.6, 0.55)), crates)])

    # A wall panel on the far face of the dividing wall, facing into the far room: no ray from
    # its front side enters the doorway, so all light reaches the near room after 2+ bounces.
    light = Geometry()
    x0, x1, y0, y1 = 2.9, 3.7, 1.7, 2.2
    light.quad((x0, y0, -WALL - LIGHT_GAP), (0.0, y1 - y0, 0.0), (x1 - x0, 0.0, 0.0))
    w.mesh("light", [(emitter("light", DOOR_RADIANCE), light)])
    w.camera("Camera", (3.7, 1.5, 2.7), (2.0, 0.9, 0.0), 1.1)
    return w.write(path)


DOOR_RADIANCE = (800.0, 720.0, 600.0)

# Corridor: a Z of three legs, 1.2 m wide and 2.5 m high.
CORRIDOR_W, CORRIDOR_H = 1.2, 2.5
CORRIDOR_RADIANCE = (2000.0, 1900.0, 1700.0)


def corridor_scene(path):
    w = GltfWriter()
    legs = [((0.0, 0.0, -5.2), (CORRIDOR_W, CORRIDOR_H, 0.0)),      # first leg, runs -Z
            ((0.0, 0.0, -5.2), (5.2, CORRIDOR_H, -4.0)),            # second leg, runs +X
            ((4.0, 0.0, -9.2), (4.0 + CORRIDOR_W, CORRIDOR_H, -4.0))]  # third leg, runs -Z
    add_shell(w, "corridor", legs, lambert("wall", WHITE), lambert("floor", FLOOR),
              lambert("ceiling", CEILING))
    light = Geometry()
    ceiling_light(light, 4.2, 5.0, -8.8, -8.0, CORRIDOR_H - LIGHT_GAP)
    w.mesh("light", [(emitter("light", CORRIDOR_RADIANCE), light)])
    w.camera("Camera", (0.35, 1.6, -0.3), (0.85, 1.2, -5.2), 1.0)
    return w.write(path)


GLOSSY_RADIANCE = (12.0, 12.0, 12.0)


def glossy_scene(path):
    w = GltfWriter()
    room = ((-3.0, 0.0, -3.0), (3.0, 3.0, 3.0))
    # Tinted side walls (warm on -X, cool on +X) give the reflections something to show.
    materials = {m["name"]: m for m in (
        lambert("wall", (0.7, 0.7, 0.7)), lambert("wall_warm", (0.7, 0.45, 0.3)),
        lambert("wall_cool", (0.3, 0.45, 0.7)), lambert("floor", (0.35, 0.35, 0.38)),
        lambert("ceiling", CEILING))}

    def material_of(center, normal, inner):
        if inner and abs(normal[0]) > 0.5:
            return "wall_warm" if normal[0] > 0 else "wall_cool"
        return shell_materials("wall", "floor", "ceiling")(center, normal, inner)

    parts = room_shell([room], WALL, material_of)
    w.mesh("room", [(materials[n], parts[n]) for n in sorted(parts)])
    sphere = uv_sphere(48, 24)
    radius = 0.32
    spheres = [
        (metal("silver_r0.05", (0.972, 0.960, 0.915), 0.05), (-1.0, -1.5)),
        (metal("gold_r0.2", (1.0, 0.766, 0.336), 0.2), (0.0, -1.5)),
        (metal("copper_r0.5", (0.955, 0.638, 0.538), 0.5), (1.0, -1.5)),
        (plastic("red_plastic_r0.05", (0.7, 0.08, 0.06), 0.05), (-1.0, -0.3)),
        (plastic("white_plastic_r0.2", (0.8, 0.8, 0.8), 0.2), (0.0, -0.3)),
        (plastic("blue_plastic_r0.5", (0.08, 0.15, 0.6), 0.5), (1.0, -0.3)),
    ]
    for material, (x, z) in spheres:
        w.mesh("sphere_" + material["name"], [(material, sphere)], translation=(x, radius, z),
               scale_=(radius, radius, radius))
    light = Geometry()
    ceiling_light(light, -0.6, 0.6, -1.5, -0.3, 3.0 - LIGHT_GAP)
    w.mesh("light", [(emitter("light", GLOSSY_RADIANCE), light)])
    w.camera("Camera", (0.0, 1.9, 2.7), (0.0, 0.25, -0.9), 0.75)
    return w.write(path)


SCENES = [("cornell-box.gltf", cornell_box), ("door.gltf", door_scene),
          ("corridor.gltf", corridor_scene), ("glossy.gltf", glossy_scene)]


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    for name, build in SCENES:
        triangles = build(os.path.join(out_dir, name))
        print("%-18s %6d triangles" % (name, triangles))


if __name__ == "__main__":
    main()
