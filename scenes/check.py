#!/usr/bin/env python3
"""Check vkskel's test scenes without a renderer (Python 3 standard library only).

Usage: python3 scenes/check.py [--preview DIR] [--size N] [--spp N] [FILE.gltf ...]
       (default: every scene of scenes/README.md's list, in the folder of this file)

Per file: the glTF structure (asset, buffers from data: URIs, views, accessors, min/max,
indices, materials and extensions, cameras); per triangle: non-degenerate, stored normals of
unit length that agree with the counter-clockwise winding; then, with a small BVH ray caster:
the camera's -Z ray hits a front face, camera rays see only front faces and never the emitter,
closed rooms (1000 random rays from the camera and from beside the light all hit), and for the
indirectly lit scenes the camera-to-light segment is blocked and named regions get no direct
light. --preview DIR also path-traces a small Lambert-only image per scene (NAME.png, exposure
0, sRGB; metals and coats are shaded as their base colour), reports how much of its radiance
arrived after zero, one and two or more bounces, and writes NAME-framing.png (headlight shading).
"""

import base64
import json
import math
import os
import random
import struct
import sys
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
SCENES = ["cornell-box.gltf", "door.gltf", "corridor.gltf", "glossy.gltf"]

# Per scene: is it closed; must the light be hidden from the camera; a region (a test on a
# point) that must receive no direct light from the emitter.
EXPECT = {
    "cornell-box.gltf": {"closed": False, "hidden_light": False, "dark": None},
    "door.gltf": {"closed": True, "hidden_light": True,
                  "dark": ("near room (z > 0)", lambda p: p[2] > 0.0)},
    "corridor.gltf": {"closed": True, "hidden_light": True,
                      "dark": ("first leg, first bend and half the second leg (x < 3)",
                               lambda p: p[0] < 3.0)},
    "glossy.gltf": {"closed": True, "hidden_light": False, "dark": None},
}

COMPONENTS = {5120: ("b", 1), 5121: ("B", 1), 5122: ("h", 2), 5123: ("H", 2), 5125: ("I", 4),
              5126: ("f", 4)}
WIDTHS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
KNOWN_EXTENSIONS = {"KHR_materials_emissive_strength", "KHR_materials_specular"}


class CheckError(Exception):
    pass


def require(condition, message):
    if not condition:
        raise CheckError(message)


# --- vectors and matrices --------------------------------------------------------------------


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def mul(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def length(a):
    return math.sqrt(dot(a, a))


def normalize(a):
    return mul(a, 1.0 / length(a))


def mat_mul(a, b):
    return [[sum(a[r][k] * b[k][c] for k in range(4)) for c in range(4)] for r in range(4)]


def trs_matrix(node):
    if "matrix" in node:
        m = node["matrix"]
        return [[m[c * 4 + r] for c in range(4)] for r in range(4)]  # column-major in glTF
    tx, ty, tz = node.get("translation", [0.0, 0.0, 0.0])
    x, y, z, w = node.get("rotation", [0.0, 0.0, 0.0, 1.0])
    sx, sy, sz = node.get("scale", [1.0, 1.0, 1.0])
    r = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    return [[r[0][0] * sx, r[0][1] * sy, r[0][2] * sz, tx],
            [r[1][0] * sx, r[1][1] * sy, r[1][2] * sz, ty],
            [r[2][0] * sx, r[2][1] * sy, r[2][2] * sz, tz],
            [0.0, 0.0, 0.0, 1.0]]


def apply_point(m, p):
    return tuple(m[r][0] * p[0] + m[r][1] * p[1] + m[r][2] * p[2] + m[r][3] for r in range(3))


def normal_matrix(m):
    """Inverse transpose of the upper 3x3 (cofactor matrix, up to a positive factor)."""
    a = [row[:3] for row in m[:3]]
    cof = [[a[(r + 1) % 3][(c + 1) % 3] * a[(r + 2) % 3][(c + 2) % 3]
            - a[(r + 1) % 3][(c + 2) % 3] * a[(r + 2) % 3][(c + 1) % 3] for c in range(3)]
           for r in range(3)]
    det = sum(a[0][c] * cof[0][c] for c in range(3))
    return cof, det


def apply_normal(cof, det, n):
    v = tuple(cof[r][0] * n[0] + cof[r][1] * n[1] + cof[r][2] * n[2] for r in range(3))
    return normalize(mul(v, 1.0 if det > 0 else -1.0))


# --- glTF reading ----------------------------------------------------------------------------


def load_buffers(doc, folder):
    buffers = []
    for i, buf in enumerate(doc.get("buffers", [])):
        uri = buf.get("uri")
        require(uri is not None, "buffer %d has no uri (a .gltf must embed or name it)" % i)
        if uri.startswith("data:"):
            header, _, payload = uri.partition(",")
            require(header.endswith(";base64"), "buffer %d: data URI is not base64" % i)
            data = base64.b64decode(payload, validate=True)
        else:
            with open(os.path.join(folder, uri), "rb") as f:
                data = f.read()
        require(len(data) >= buf["byteLength"],
                "buffer %d: %d bytes, byteLength says %d" % (i, len(data), buf["byteLength"]))
        buffers.append(data)
    return buffers


def read_accessor(doc, buffers, index):
    require(0 <= index < len(doc["accessors"]), "accessor %d out of range" % index)
    acc = doc["accessors"][index]
    require(acc["componentType"] in COMPONENTS, "accessor %d: bad componentType" % index)
    require(acc["type"] in WIDTHS, "accessor %d: bad type" % index)
    fmt, size = COMPONENTS[acc["componentType"]]
    width = WIDTHS[acc["type"]]
    view = doc["bufferViews"][acc["bufferView"]]
    data = buffers[view["buffer"]]
    view_offset = view.get("byteOffset", 0)
    require(view_offset + view["byteLength"] <= len(data), "bufferView past its buffer")
    stride = view.get("byteStride", size * width)
    offset = view_offset + acc.get("byteOffset", 0)
    require(offset % size == 0, "accessor %d: misaligned (offset %d)" % (index, offset))
    count = acc["count"]
    end = acc.get("byteOffset", 0) + stride * (count - 1) + size * width
    require(count > 0 and end <= view["byteLength"], "accessor %d: past its bufferView" % index)
    out = []
    for i in range(count):
        values = struct.unpack_from("<%d%s" % (width, fmt), data, offset + i * stride)
        out.append(values if width > 1 else values[0])
    return acc, out


def check_material(doc, i, used):
    m = doc["materials"][i]
    pbr = m.get("pbrMetallicRoughness")
    require(pbr is not None, "material %d has no pbrMetallicRoughness" % i)
    for key in ("baseColorFactor", "metallicFactor", "roughnessFactor"):
        require(key in pbr, "material %d (%s): no %s" % (i, m.get("name"), key))
    require(len(pbr["baseColorFactor"]) == 4 and all(0 <= c <= 1 for c in pbr["baseColorFactor"]),
            "material %d: baseColorFactor" % i)
    require(0 <= pbr["metallicFactor"] <= 1 and 0 <= pbr["roughnessFactor"] <= 1,
            "material %d: metallic/roughness out of [0, 1]" % i)
    for ext in m.get("extensions", {}):
        require(ext in used, "material %d uses %s, not in extensionsUsed" % (i, ext))
    emissive = m.get("emissiveFactor", [0.0, 0.0, 0.0])
    require(all(0 <= c <= 1 for c in emissive), "material %d: emissiveFactor out of [0, 1]" % i)
    strength = m.get("extensions", {}).get("KHR_materials_emissive_strength", {})
    if max(emissive) > 0:
        require("emissiveStrength" in strength, "emissive material %d lacks its strength" % i)
        require(max(emissive) == 1.0, "emissive material %d: factor not scaled to max 1" % i)
    s = strength.get("emissiveStrength", 1.0)
    return tuple(c * s for c in emissive)


def load_scene(path):
    """Validate the file; return world triangles, emitters and the camera."""
    with open(path, "r", encoding="utf-8") as f:
        doc = json.load(f)
    require(doc.get("asset", {}).get("version") == "2.0", "asset.version is not 2.0")
    used = set(doc.get("extensionsUsed", []))
    require(used <= KNOWN_EXTENSIONS, "unknown extensions used: %s" % (used - KNOWN_EXTENSIONS))
    require(set(doc.get("extensionsRequired", [])) <= used, "extensionsRequired not in Used")
    buffers = load_buffers(doc, os.path.dirname(path))
    radiance = [check_material(doc, i, used) for i in range(len(doc.get("materials", [])))]

    stats = {"triangles": 0, "flat": 0, "smooth": 0}
    # (p0, p1, p2, geometric unit normal, emitted radiance or None, double-sided, base colour)
    triangles = []

    def visit_mesh(mesh_index, world):
        mesh = doc["meshes"][mesh_index]
        cof, det = normal_matrix(world)
        require(det > 0, "mesh %d: a mirroring transform would flip its winding" % mesh_index)
        for p_i, prim in enumerate(mesh["primitives"]):
            where = "mesh %d (%s) primitive %d" % (mesh_index, mesh.get("name"), p_i)
            require(prim.get("mode", 4) == 4, where + ": not triangles")
            attrs = prim["attributes"]
            require("POSITION" in attrs and "NORMAL" in attrs, where + ": needs POSITION, NORMAL")
            pacc, pos = read_accessor(doc, buffers, attrs["POSITION"])
            nacc, nor = read_accessor(doc, buffers, attrs["NORMAL"])
            require(pacc["type"] == "VEC3" and pacc["componentType"] == 5126, where + ": POSITION")
            require(nacc["type"] == "VEC3" and nacc["componentType"] == 5126, where + ": NORMAL")
            require(len(nor) == len(pos), where + ": NORMAL count differs from POSITION")
            require("min" in pacc and "max" in pacc, where + ": POSITION lacks min/max")
            for a in range(3):
                lo, hi = min(p[a] for p in pos), max(p[a] for p in pos)
                require(abs(pacc["min"][a] - lo) <= 1e-6 and abs(pacc["max"][a] - hi) <= 1e-6,
                        where + ": POSITION min/max disagree with the data")
            for n in nor:
                require(abs(length(n) - 1.0) < 1e-4, where + ": normal not of unit length")
            if "indices" in prim:
                iacc, idx = read_accessor(doc, buffers, prim["indices"])
                require(iacc["componentType"] in (5123, 5125), where + ": indices not uint16/32")
                require(iacc["type"] == "SCALAR", where + ": indices not SCALAR")
            else:
                idx = list(range(len(pos)))
            require(len(idx) % 3 == 0, where + ": index count not a multiple of 3")
            require(all(0 <= i < len(pos) for i in idx), where + ": index out of range")
            mat = prim.get("material")
            require(mat is not None and 0 <= mat < len(radiance), where + ": material")
            emitted = radiance[mat] if max(radiance[mat]) > 0 else None
            double = doc["materials"][mat].get("doubleSided", False)
            base = tuple(doc["materials"][mat]["pbrMetallicRoughness"]["baseColorFactor"][:3])
            for t in range(0, len(idx), 3):
                a, b, c = idx[t], idx[t + 1], idx[t + 2]
                geo = cross(sub(pos[b], pos[a]), sub(pos[c], pos[a]))
                require(length(geo) > 1e-12, where + ": degenerate triangle %d" % (t // 3))
                geo = normalize(geo)
                cosines = [dot(geo, nor[v]) for v in (a, b, c)]
                require(min(cosines) > 0.0,
                        where + ": triangle %d winding disagrees with its normals" % (t // 3))
                if min(cosines) > 0.9999:
                    stats["flat"] += 1
                else:
                    stats["smooth"] += 1
                w = [apply_point(world, pos[v]) for v in (a, b, c)]
                wn = cross(sub(w[1], w[0]), sub(w[2], w[0]))
                require(dot(normalize(wn), apply_normal(cof, det, nor[a])) > 0,
                        where + ": transformed winding disagrees with transformed normal")
                triangles.append((w[0], w[1], w[2], normalize(wn), emitted, double, base))
                stats["triangles"] += 1

    camera = None
    identity = [[1.0 if r == c else 0.0 for c in range(4)] for r in range(4)]
    seen = set()

    def visit(node_index, parent):
        nonlocal camera
        require(node_index not in seen, "node %d reached twice (cycle or shared)" % node_index)
        seen.add(node_index)
        node = doc["nodes"][node_index]
        world = mat_mul(parent, trs_matrix(node))
        if "rotation" in node:
            require(abs(math.sqrt(sum(c * c for c in node["rotation"])) - 1) < 1e-5,
                    "node %d: rotation quaternion not normalized" % node_index)
        if "mesh" in node:
            visit_mesh(node["mesh"], world)
        if "camera" in node and camera is None:
            cam = doc["cameras"][node["camera"]]
            require(cam["type"] == "perspective", "camera not perspective")
            persp = cam["perspective"]
            require(persp["yfov"] > 0 and persp.get("znear", 0) > 0, "camera yfov/znear")
            require(node.get("name"), "camera node %d has no name" % node_index)
            eye = apply_point(world, (0.0, 0.0, 0.0))
            axes = [normalize(sub(apply_point(world, e), eye))
                    for e in ((1, 0, 0), (0, 1, 0), (0, 0, -1))]
            camera = {"name": node["name"], "eye": eye, "right": axes[0], "up": axes[1],
                      "forward": axes[2], "yfov": persp["yfov"],
                      "aspect": persp.get("aspectRatio", 1.0)}
        for child in node.get("children", []):
            visit(child, world)

    for root in doc["scenes"][doc.get("scene", 0)]["nodes"]:
        visit(root, identity)
    require(camera is not None, "no camera")
    return doc, triangles, camera, stats


# --- BVH ray caster --------------------------------------------------------------------------


class Bvh:
    LEAF = 4

    def __init__(self, triangles):
        self.tris = [(t[0], sub(t[1], t[0]), sub(t[2], t[0])) for t in triangles]
        self.info = triangles
        order = list(range(len(triangles)))
        cent = [mul(add(add(t[0], t[1]), t[2]), 1.0 / 3.0) for t in triangles]
        self.nodes = []  # [lo, hi, left/first, right/-count]
        self.order = []
        self._build(order, cent)

    def _bounds(self, ids):
        lo = [math.inf] * 3
        hi = [-math.inf] * 3
        for i in ids:
            for p in self.info[i][:3]:
                for a in range(3):
                    lo[a] = min(lo[a], p[a])
                    hi[a] = max(hi[a], p[a])
        return [x - 1e-7 for x in lo], [x + 1e-7 for x in hi]

    def _build(self, ids, cent):
        lo, hi = self._bounds(ids)
        index = len(self.nodes)
        self.nodes.append(None)
        if len(ids) <= self.LEAF:
            self.nodes[index] = (lo, hi, len(self.order), -len(ids))
            self.order.extend(ids)
            return index
        axis = max(range(3), key=lambda a: hi[a] - lo[a])
        ids.sort(key=lambda i: cent[i][axis])
        half = len(ids) // 2
        left = self._build(ids[:half], cent)
        right = self._build(ids[half:], cent)
        self.nodes[index] = (lo, hi, left, right)
        return index

    def intersect(self, o, d, tmax=math.inf):
        """Closest hit: (t, triangle index) or None."""
        inv = tuple(1.0 / c if c != 0.0 else 1e30 for c in d)
        best_t, best = tmax, None
        stack = [0]
        tris, nodes, order = self.tris, self.nodes, self.order
        while stack:
            lo, hi, a, b = nodes[stack.pop()]
            t0, t1 = 0.0, best_t
            for k in range(3):
                ta = (lo[k] - o[k]) * inv[k]
                tb = (hi[k] - o[k]) * inv[k]
                if ta > tb:
                    ta, tb = tb, ta
                if ta > t0:
                    t0 = ta
                if tb < t1:
                    t1 = tb
                if t0 > t1:
                    break
            else:
                if b >= 0:
                    stack.append(a)
                    stack.append(b)
                    continue
                for i in order[a:a - b]:
                    v0, e1, e2 = tris[i]
                    px = d[1] * e2[2] - d[2] * e2[1]
                    py = d[2] * e2[0] - d[0] * e2[2]
                    pz = d[0] * e2[1] - d[1] * e2[0]
                    det = e1[0] * px + e1[1] * py + e1[2] * pz
                    if -1e-14 < det < 1e-14:
                        continue
                    f = 1.0 / det
                    sx, sy, sz = o[0] - v0[0], o[1] - v0[1], o[2] - v0[2]
                    u = (sx * px + sy * py + sz * pz) * f
                    if u < 0.0 or u > 1.0:
                        continue
                    qx = sy * e1[2] - sz * e1[1]
                    qy = sz * e1[0] - sx * e1[2]
                    qz = sx * e1[1] - sy * e1[0]
                    v = (d[0] * qx + d[1] * qy + d[2] * qz) * f
                    if v < 0.0 or u + v > 1.0:
                        continue
                    t = (e2[0] * qx + e2[1] * qy + e2[2] * qz) * f
                    if 1e-7 < t < best_t:
                        best_t, best = t, i
        return None if best is None else (best_t, best)


def camera_ray(cam, sx, sy):
    """Ray through image position (sx, sy) in [-1, 1]^2, +sy up."""
    h = math.tan(0.5 * cam["yfov"])
    d = add(add(cam["forward"], mul(cam["right"], sx * h * cam["aspect"])), mul(cam["up"], sy * h))
    return cam["eye"], normalize(d)


def sample_triangle(t, rng):
    u, v = rng.random(), rng.random()
    if u + v > 1.0:
        u, v = 1.0 - u, 1.0 - v
    return add(t[0], add(mul(sub(t[1], t[0]), u), mul(sub(t[2], t[0]), v)))


def area(t):
    return 0.5 * length(cross(sub(t[1], t[0]), sub(t[2], t[0])))


def random_direction(rng):
    z = 2.0 * rng.random() - 1.0
    phi = 2.0 * math.pi * rng.random()
    r = math.sqrt(max(0.0, 1.0 - z * z))
    return (r * math.cos(phi), r * math.sin(phi), z)


def visible(bvh, p, q):
    """Is the open segment p -> q free of geometry?"""
    d = sub(q, p)
    dist = length(d)
    d = mul(d, 1.0 / dist)
    return bvh.intersect(p, d, dist * (1.0 - 1e-6)) is None


# --- the checks ------------------------------------------------------------------------------


def check_file(path, expect, report):
    doc, tris, cam, stats = load_scene(path)
    rng = random.Random(12345)
    bvh = Bvh(tris)
    emitters = [i for i, t in enumerate(tris) if t[4] is not None]
    require(emitters, "no emissive triangle")
    light_area = sum(area(tris[i]) for i in emitters)
    centroid = (0.0, 0.0, 0.0)
    light_normal = (0.0, 0.0, 0.0)
    for i in emitters:
        c = mul(add(add(tris[i][0], tris[i][1]), tris[i][2]), 1.0 / 3.0)
        centroid = add(centroid, mul(c, area(tris[i]) / light_area))
        light_normal = add(light_normal, mul(tris[i][3], area(tris[i])))
    light_normal = normalize(light_normal)
    radiance = tris[emitters[0]][4]
    lo = [min(p[a] for t in tris for p in t[:3]) for a in range(3)]
    hi = [max(p[a] for t in tris for p in t[:3]) for a in range(3)]
    report("  %d triangles (%d flat, %d smooth), bounds %s .. %s" % (
        stats["triangles"], stats["flat"], stats["smooth"],
        fmt3(lo), fmt3(hi)))
    report("  light: %d triangles, area %.4f m^2, centroid %s, normal %s, radiance %s" % (
        len(emitters), light_area, fmt3(centroid), fmt3(light_normal), fmt3(radiance)))
    report("  camera %r at %s looking %s, yfov %.4f, aspect %.3f" % (
        cam["name"], fmt3(cam["eye"]), fmt3(cam["forward"]), cam["yfov"], cam["aspect"]))

    # The camera's -Z ray hits a front face.
    hit = bvh.intersect(cam["eye"], cam["forward"])
    require(hit is not None, "the camera's -Z ray hits nothing")
    require(dot(tris[hit[1]][3], cam["forward"]) < 0, "the camera's -Z ray hits a back face")
    report("  ok: camera -Z ray hits a front face at %.3f m" % hit[0])

    # Camera rays over the image: front faces only, the emitter only where allowed.
    n = 32
    misses = back = light_px = 0
    hits = []
    for j in range(n):
        for i in range(n):
            o, d = camera_ray(cam, (2 * i + 1) / n - 1, 1 - (2 * j + 1) / n)
            h = bvh.intersect(o, d)
            if h is None:
                misses += 1
                continue
            t = tris[h[1]]
            if dot(t[3], d) >= 0:
                back += 1
            if t[4] is not None:
                light_px += 1
            hits.append((add(o, mul(d, h[0])), t[3]))
    require(back == 0, "%d of %d camera rays hit back faces" % (back, n * n))
    if expect["closed"]:
        require(misses == 0, "%d of %d camera rays escape" % (misses, n * n))
    if expect["hidden_light"]:
        require(light_px == 0, "the camera sees the emitter in %d of %d pixels" % (light_px, n * n))
    report("  ok: %dx%d camera rays: %d miss, 0 back faces, %d see the emitter" % (
        n, n, misses, light_px))

    if expect["hidden_light"]:
        require(not visible(bvh, cam["eye"], centroid), "camera sees the light's centroid")
        samples = [sample_triangle(tris[emitters[k % len(emitters)]], rng) for k in range(2000)]
        seen = sum(visible(bvh, cam["eye"], q) for q in samples)
        require(seen == 0, "camera sees %d of 2000 points of the light" % seen)
        report("  ok: camera -> light centroid blocked; 0 of 2000 light points visible")

    if expect["closed"]:
        inner = add(centroid, mul(light_normal, 0.05))
        for name, origin in (("camera", cam["eye"]), ("light", inner)):
            escaped = into_wall = 0
            for _ in range(1000):
                d = random_direction(rng)
                h = bvh.intersect(origin, d)
                if h is None:
                    escaped += 1
                elif dot(tris[h[1]][3], d) >= 0:
                    into_wall += 1  # a back face: the ray slipped into a wall through a crack
            require(escaped == 0, "%d of 1000 rays from the %s escape" % (escaped, name))
            require(into_wall == 0, "%d of 1000 rays from the %s hit back faces" % (into_wall,
                                                                                   name))
        report("  ok: closed: of 1000 random rays from the camera and from the light, none "
               "escapes and none hits a back face")

    def directly_lit(p, normal, tries):
        origin = add(p, mul(normal, 1e-4))
        for _ in range(tries):
            q = sample_triangle(tris[emitters[rng.randrange(len(emitters))]], rng)
            to_light = sub(q, origin)
            if dot(to_light, normal) <= 0 or dot(to_light, light_normal) >= 0:
                continue
            if visible(bvh, origin, q):
                return True
        return False

    if expect["dark"] is not None:
        label, region = expect["dark"]
        candidates = [t for t in tris if t[4] is None and region(mul(add(add(t[0], t[1]), t[2]),
                                                                     1.0 / 3.0))]
        weights = [area(t) for t in candidates]
        lit = 0
        for _ in range(3000):
            t = rng.choices(candidates, weights)[0]
            p = sample_triangle(t, rng)
            if region(p) and directly_lit(p, t[3], 8):
                lit += 1
        require(lit == 0, "%d of 3000 points in the %s see the light" % (lit, label))
        report("  ok: 0 of 3000 surface points in the %s see the light (8 light samples each)"
               % label)
        lit_px = sum(directly_lit(p, nrm, 16) for p, nrm in hits)
        report("  info: %d of %d camera-ray hits are directly lit (16 light samples each)" % (
            lit_px, len(hits)))
    return doc, tris, cam, bvh, emitters, light_normal


def fmt3(v):
    return "(%s)" % ", ".join("%.4g" % c for c in v)


# --- optional preview: a crude Lambert path tracer ------------------------------------------


def preview(path, scene, size, spp, out_dir, report):
    doc, tris, cam, bvh, emitters, light_normal = scene
    # Albedo per triangle: its base colour (the preview treats every surface as Lambertian).
    albedo = [t[6] for t in tris]
    light_tris = [tris[i] for i in emitters]
    areas = [area(t) for t in light_tris]
    total_area = sum(areas)
    rng = random.Random(7)
    image = []
    by_bounce = [0.0] * 8
    for j in range(size):
        for i in range(size):
            pixel = [0.0, 0.0, 0.0]
            for s in range(spp):
                sx = (2 * (i + rng.random())) / size - 1
                sy = 1 - (2 * (j + rng.random())) / size
                o, d = camera_ray(cam, sx, sy)
                contrib = trace(bvh, tris, albedo, light_tris, areas, total_area, o, d, rng)
                for k, c in enumerate(contrib):
                    by_bounce[min(k, 7)] += sum(c) / 3.0
                    for a in range(3):
                        pixel[a] += c[a] / spp
            image.append(pixel)
    name = os.path.splitext(os.path.basename(path))[0]
    write_png(os.path.join(out_dir, name + ".png"), image, size)
    write_png(os.path.join(out_dir, name + "-framing.png"), framing(bvh, tris, cam, 4 * size),
              4 * size)
    total = sum(by_bounce) or 1.0
    mean = [sum(p[a] for p in image) / len(image) for a in range(3)]
    report("  preview %s.png (%dx%d, %d spp): mean radiance %s; radiance share by bounces: "
           "0: %.3f, 1: %.3f, 2+: %.3f" % (name, size, size, spp, fmt3(mean),
                                           by_bounce[0] / total, by_bounce[1] / total,
                                           sum(by_bounce[2:]) / total))


def framing(bvh, tris, cam, size):
    """Headlight shading (base colour by the cosine to the eye), emitters white, misses blue."""
    image = []
    for j in range(size):
        for i in range(size):
            o, d = camera_ray(cam, (2 * i + 1) / size - 1, 1 - (2 * j + 1) / size)
            h = bvh.intersect(o, d)
            if h is None:
                image.append((0.0, 0.0, 0.5))
                continue
            t = tris[h[1]]
            if t[4] is not None:
                image.append((1.0, 1.0, 1.0))
                continue
            shade = 0.15 + 0.85 * abs(dot(t[3], d))
            image.append(tuple(0.6 * c * shade for c in t[6]))
    return image


def trace(bvh, tris, albedo, light_tris, areas, total_area, o, d, rng):
    """Contributions per bounce count: [emission seen directly, after 1 bounce, ...]."""
    contrib = []
    throughput = (1.0, 1.0, 1.0)
    for depth in range(8):
        h = bvh.intersect(o, d)
        if h is None:
            break
        t = tris[h[1]]
        p = add(o, mul(d, h[0]))
        if depth == 0:
            front = dot(t[3], d) < 0
            contrib.append(t[4] if (t[4] is not None and front) else (0.0, 0.0, 0.0))
        n = t[3] if dot(t[3], d) < 0 else mul(t[3], -1.0)
        a = albedo[h[1]]
        throughput = tuple(throughput[k] * a[k] for k in range(3))
        # Next-event estimation: one point on the emitters, chosen by area.
        lt = rng.choices(light_tris, areas)[0]
        q = sample_triangle(lt, rng)
        origin = add(p, mul(n, 1e-5))
        w = sub(q, origin)
        dist2 = dot(w, w)
        w = mul(w, 1.0 / math.sqrt(dist2))
        cos_p, cos_l = dot(n, w), -dot(lt[3], w)
        direct = (0.0, 0.0, 0.0)
        if cos_p > 0 and cos_l > 0 and visible(bvh, origin, q):
            g = cos_p * cos_l / dist2 * total_area / math.pi
            direct = tuple(throughput[k] * lt[4][k] * g for k in range(3))
        contrib.append(direct)
        if max(throughput) < 1e-3:
            break
        # Cosine-weighted continuation (albedo already in the throughput).
        u1, u2 = rng.random(), rng.random()
        r, phi = math.sqrt(u1), 2 * math.pi * u2
        tangent = normalize(cross(n, (1.0, 0.0, 0.0) if abs(n[0]) < 0.9 else (0.0, 1.0, 0.0)))
        bitangent = cross(n, tangent)
        d = normalize(add(add(mul(tangent, r * math.cos(phi)), mul(bitangent, r * math.sin(phi))),
                          mul(n, math.sqrt(max(0.0, 1 - u1)))))
        o = origin
    return contrib


def write_png(path, image, size):
    def encode(c):
        c = max(0.0, min(1.0, c))
        c = 12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055
        return int(round(255 * c))

    rows = b"".join(b"\x00" + bytes(encode(c) for px in image[r * size:(r + 1) * size] for c in px)
                    for r in range(size))

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(
            ">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", size, size, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def main(argv):
    preview_dir, size, spp, files = None, 48, 16, []
    args = list(argv)
    while args:
        a = args.pop(0)
        if a == "--preview":
            preview_dir = args.pop(0)
        elif a == "--size":
            size = int(args.pop(0))
        elif a == "--spp":
            spp = int(args.pop(0))
        else:
            files.append(a)
    if not files:
        files = [os.path.join(HERE, s) for s in SCENES]
    failures = 0
    for path in files:
        name = os.path.basename(path)
        print(name)
        expect = EXPECT.get(name, {"closed": False, "hidden_light": False, "dark": None})
        try:
            scene = check_file(path, expect, print)
            if preview_dir:
                os.makedirs(preview_dir, exist_ok=True)
                preview(path, scene, size, spp, preview_dir, print)
        except (CheckError, KeyError, IndexError, ValueError, OSError) as e:
            failures += 1
            print("  FAIL: %s" % e)
    print("all scenes pass" if failures == 0 else "%d scene(s) FAIL" % failures)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
