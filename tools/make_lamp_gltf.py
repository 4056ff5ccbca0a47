#!/usr/bin/env python3
"""Writes assets/gltf/lamp_post.gltf: footlight's own small glTF test model (no third-party
data). A lamp post: a base, a post and a glowing head, each a box with its own material
(pbrMetallicRoughness, the head emissive); in the head a point light `bulb` and under it a
spot light `cone` pointing down (KHR_lights_punctual); a perspective camera `view`.
Everything is in one file (a base64 data: URI buffer). Run from the repository root."""
import base64, json, math, struct

def box(sx, sy, sz):
    """24 vertices (4 per face, with the face's normal) and 36 indices, centred at 0."""
    pos, nrm, idx = [], [], []
    for axis in range(3):
        for sign in (1, -1):
            n = [0, 0, 0]; n[axis] = sign
            u = [0, 0, 0]; u[(axis + 1) % 3] = 1
            v = [0, 0, 0]; v[(axis + 2) % 3] = 1
            if sign < 0:
                u, v = v, u
            base = len(pos)
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = [n[i] + a * u[i] + b * v[i] for i in range(3)]
                pos.append([p[0] * sx / 2, p[1] * sy / 2, p[2] * sz / 2])
                nrm.append(n)
            idx += [base, base + 1, base + 2, base, base + 2, base + 3]
    return pos, nrm, idx

parts = [("base", (0.8, 0.1, 0.8), 0.05), ("post", (0.12, 2.0, 0.12), 1.1), ("head", (0.4, 0.3, 0.4), 2.25)]
buf = bytearray(); views = []; accessors = []; meshes = []
for k, (name, size, _) in enumerate(parts):
    pos, nrm, idx = box(*size)
    for data, fmt, kind, target in ((pos, "3f", "VEC3", 34962), (nrm, "3f", "VEC3", 34962), (idx, "H", "SCALAR", 34963)):
        while len(buf) % 4:
            buf.append(0)
        start = len(buf)
        for item in data:
            buf += struct.pack("<" + fmt, *(item if isinstance(item, list) else [item]))
        views.append({"buffer": 0, "byteOffset": start, "byteLength": len(buf) - start, "target": target})
        acc = {"bufferView": len(views) - 1, "componentType": 5126 if fmt == "3f" else 5123, "count": len(data), "type": kind}
        if data is pos:
            acc["min"] = [min(p[i] for p in pos) for i in range(3)]
            acc["max"] = [max(p[i] for p in pos) for i in range(3)]
        accessors.append(acc)
    a = 3 * k
    meshes.append({"name": name, "primitives": [{"attributes": {"POSITION": a, "NORMAL": a + 1}, "indices": a + 2, "material": k}]})
materials = [
    {"name": "stone", "pbrMetallicRoughness": {"baseColorFactor": [0.35, 0.33, 0.3, 1], "metallicFactor": 0, "roughnessFactor": 0.9}},
    {"name": "iron", "pbrMetallicRoughness": {"baseColorFactor": [0.25, 0.27, 0.3, 1], "metallicFactor": 0.8, "roughnessFactor": 0.4}},
    {"name": "glass", "pbrMetallicRoughness": {"baseColorFactor": [1, 0.9, 0.6, 1], "metallicFactor": 0, "roughnessFactor": 0.2},
     "emissiveFactor": [1, 0.8, 0.45]},
]
down = [-math.sqrt(0.5), 0, 0, math.sqrt(0.5)]  # -Z turned to -Y: 90 degrees about +X, negated
nodes = [
    {"name": "lamp", "children": [1, 2, 3]},
    {"name": "base", "mesh": 0, "translation": [0, 0.05, 0]},
    {"name": "post", "mesh": 1, "translation": [0, 1.1, 0]},
    {"name": "head", "mesh": 2, "translation": [0, 2.25, 0], "children": [4, 5]},
    {"name": "bulb", "translation": [0, 0, 0.3], "extensions": {"KHR_lights_punctual": {"light": 0}}},
    {"name": "cone", "translation": [0, -0.2, 0], "rotation": down, "extensions": {"KHR_lights_punctual": {"light": 1}}},
    {"name": "view", "camera": 0, "translation": [0, 1.5, 5], "rotation": [-0.0436, 0, 0, 0.999]},
]
gltf = {
    "asset": {"version": "2.0", "generator": "footlight tools/make_lamp_gltf.py"},
    "extensionsUsed": ["KHR_lights_punctual"],
    "extensions": {"KHR_lights_punctual": {"lights": [
        {"name": "bulb", "type": "point", "color": [1, 0.85, 0.6], "intensity": 6},
        {"name": "cone", "type": "spot", "color": [1, 0.9, 0.7], "intensity": 25,
         "spot": {"innerConeAngle": 0.35, "outerConeAngle": 0.6}},
    ]}},
    "scene": 0, "scenes": [{"name": "street", "nodes": [0, 6]}],
    "nodes": nodes, "meshes": meshes, "materials": materials,
    "cameras": [{"name": "view", "type": "perspective", "perspective": {"yfov": 0.7, "znear": 0.1, "zfar": 100}}],
    "accessors": accessors, "bufferViews": views,
    "buffers": [{"byteLength": len(buf), "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(buf)).decode()}],
}
with open("assets/gltf/lamp_post.gltf", "w") as f:
    json.dump(gltf, f, indent=1)
    f.write("\n")
