#!/usr/bin/env python3
"""Writes the small glTF fixtures of tests/core/io/gltf_file_tests.cpp (run from anywhere).

skinned.gltf (data URI), skinned_external.gltf + .bin, skinned.glb: one scene
  Armature (translation (1,0,0), 90 degrees about +X) -> hips -> spine -> head, plus a skinned
  triangle "body" under Armature; skin joints [hips, spine, head].
  animation 0 "walk" (1 s): hips translation LINEAR (0,1,0) -> (2,1,0); spine rotation STEP
  identity -> 90 degrees about +Z at 0.5 s; spine translation CUBICSPLINE (0,0.5,0) -> (0,0.5,0)
  with out-tangent (1,0,0) and in-tangent (-1,0,0), so x = 0.25 at 0.5 s; head rotation LINEAR
  identity -> 90 degrees about +Y stored with a flipped sign (the long way unless aligned).
  animation 1 (unnamed, 2 s): hips rotation LINEAR identity -> 90 degrees about +Y.
node_tree.gltf: no skin; root -> child, child rotation LINEAR over 1 s.
morph_prop.gltf: Armature -> hips -> spine, a skinned triangle "body" with one morph target,
  and a prop "lamp" under Armature that is not a joint. animation 0 "wave" (1 s): hips
  translation LINEAR (0,1,0) -> (0,1,1); body morph weights LINEAR 0 -> 1 (keys 0, 0.5, 1 s:
  0, 0.25, 1); lamp translation LINEAR (0.5,2,0) -> (0.5,2,3).
textured_skin.gltf: base (origin) -> tip (0,1,0), skin [base, tip], a unit quad in the XY
  plane (x 0..1, y 0..1) as two indexed (u16) triangles facing +Z, NORMAL, TEXCOORD_0, JOINTS_0
  as u16 and WEIGHTS_0 as normalized u8: the y = 0 vertices on base, y = 1 on tip; material
  "paint" with baseColorFactor (1, 0.5, 0.25, 1) and a 2x2 PNG (red, green / blue, white)
  through a CLAMP_TO_EDGE sampler; animation "bend" (1 s): tip rotation 0 -> 90 deg about +Z.
  textured_bad_image.gltf: the same with an image that is not a PNG;
  skin_no_weights.gltf: skinned.gltf without WEIGHTS_0; skin_bad_joint.gltf: skinned.gltf with
  a vertex weighted on joint 9 of 3.
Malformed: truncated.glb, bad_json.gltf, accessor_beyond_buffer.gltf, bad_sampler.gltf,
  unsupported_interpolation.gltf, no_nodes.gltf, node_cycle.gltf.
"""
import base64
import json
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def quat(axis, degrees):
    half = math.radians(degrees) / 2
    s = math.sin(half)
    return [axis[0] * s, axis[1] * s, axis[2] * s, math.cos(half)]


class Builder:
    def __init__(self):
        self.bin = bytearray()
        self.views = []
        self.accessors = []

    def add(self, values, type_, count, min_max=False, target=None):
        while len(self.bin) % 4:
            self.bin.append(0)
        offset = len(self.bin)
        self.bin += struct.pack("<%df" % len(values), *values)
        view = {"buffer": 0, "byteOffset": offset, "byteLength": 4 * len(values)}
        if target:
            view["target"] = target
        self.views.append(view)
        acc = {"bufferView": len(self.views) - 1, "componentType": 5126, "count": count,
               "type": type_}
        if min_max:
            n = len(values) // count
            acc["min"] = [min(values[i::n]) for i in range(n)]
            acc["max"] = [max(values[i::n]) for i in range(n)]
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def add_bytes(self, data, component_type, type_, count, target=None):
        while len(self.bin) % 4:
            self.bin.append(0)
        offset = len(self.bin)
        self.bin += data
        view = {"buffer": 0, "byteOffset": offset, "byteLength": len(data)}
        if target:
            view["target"] = target
        self.views.append(view)
        self.accessors.append({"bufferView": len(self.views) - 1,
                               "componentType": component_type, "count": count, "type": type_})
        return len(self.accessors) - 1


def skinned_document():
    b = Builder()
    positions = [0, 0, 0, 0.5, 0, 0, 0, 1.5, 0]
    pos = b.add(positions, "VEC3", 3, min_max=True, target=34962)
    joints = b.add_bytes(bytes([0, 0, 0, 0, 0, 1, 0, 0, 1, 2, 0, 0]), 5121, "VEC4", 3, 34962)
    weights = b.add([1, 0, 0, 0, 0.5, 0.5, 0, 0, 0.5, 0.5, 0, 0], "VEC4", 3, target=34962)
    # Inverse bind matrices of hips (0,1,0), spine (0,1.5,0), head (0,1.75,0) in skeleton space.
    ibm = []
    for y in (1.0, 1.5, 1.75):
        ibm += [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -y, 0, 1]
    ibm_acc = b.add(ibm, "MAT4", 3)
    t01 = b.add([0.0, 1.0], "SCALAR", 2, min_max=True)
    t_step = b.add([0.0, 0.5], "SCALAR", 2, min_max=True)
    t02 = b.add([0.0, 2.0], "SCALAR", 2, min_max=True)
    hips_t = b.add([0, 1, 0, 2, 1, 0], "VEC3", 2)
    spine_r = b.add([0, 0, 0, 1] + quat((0, 0, 1), 90), "VEC4", 2)
    spine_t = b.add([0, 0, 0, 0, 0.5, 0, 1, 0, 0, -1, 0, 0, 0, 0.5, 0, 0, 0, 0], "VEC3", 6)
    head_r = b.add([0, 0, 0, 1] + [-c for c in quat((0, 1, 0), 90)], "VEC4", 2)
    hips_r = b.add([0, 0, 0, 1] + quat((0, 1, 0), 90), "VEC4", 2)
    doc = {
        "asset": {"version": "2.0", "generator": "make_fixtures.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [
            {"name": "Armature", "translation": [1, 0, 0], "rotation": quat((1, 0, 0), 90),
             "children": [1, 4]},
            {"name": "hips", "translation": [0, 1, 0], "children": [2]},
            {"name": "spine", "translation": [0, 0.5, 0], "children": [3]},
            {"name": "head", "translation": [0, 0.25, 0]},
            {"name": "body", "mesh": 0, "skin": 0},
        ],
        "meshes": [{"name": "triangle", "primitives": [{
            "attributes": {"POSITION": pos, "JOINTS_0": joints, "WEIGHTS_0": weights},
            "material": 0}]}],
        "materials": [{"name": "grey", "pbrMetallicRoughness": {
            "baseColorFactor": [0.5, 0.5, 0.5, 1]}}],
        "skins": [{"joints": [1, 2, 3], "inverseBindMatrices": ibm_acc, "skeleton": 1}],
        "animations": [
            {"name": "walk",
             "samplers": [{"input": t01, "output": hips_t, "interpolation": "LINEAR"},
                          {"input": t_step, "output": spine_r, "interpolation": "STEP"},
                          {"input": t01, "output": spine_t, "interpolation": "CUBICSPLINE"},
                          {"input": t01, "output": head_r}],
             "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}},
                          {"sampler": 1, "target": {"node": 2, "path": "rotation"}},
                          {"sampler": 2, "target": {"node": 2, "path": "translation"}},
                          {"sampler": 3, "target": {"node": 3, "path": "rotation"}}]},
            {"samplers": [{"input": t02, "output": hips_r}],
             "channels": [{"sampler": 0, "target": {"node": 1, "path": "rotation"}}]},
        ],
        "accessors": b.accessors,
        "bufferViews": b.views,
    }
    return doc, bytes(b.bin)


def morph_prop_document():
    b = Builder()
    pos = b.add([0, 0, 0, 0.5, 0, 0, 0, 1.5, 0], "VEC3", 3, min_max=True, target=34962)
    delta = b.add([0, 0, 0, 0, 0, 0, 0, 0, 0.5], "VEC3", 3, min_max=True, target=34962)
    joints = b.add_bytes(bytes([0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0]), 5121, "VEC4", 3, 34962)
    weights = b.add([1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0], "VEC4", 3, target=34962)
    ibm = []
    for y in (1.0, 1.5):
        ibm += [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -y, 0, 1]
    ibm_acc = b.add(ibm, "MAT4", 2)
    t01 = b.add([0.0, 1.0], "SCALAR", 2, min_max=True)
    t_morph = b.add([0.0, 0.5, 1.0], "SCALAR", 3, min_max=True)
    hips_t = b.add([0, 1, 0, 0, 1, 1], "VEC3", 2)
    morph_w = b.add([0, 0.25, 1], "SCALAR", 3)
    lamp_t = b.add([0.5, 2, 0, 0.5, 2, 3], "VEC3", 2)
    doc = {
        "asset": {"version": "2.0", "generator": "make_fixtures.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [
            {"name": "Armature", "children": [1, 3, 4]},
            {"name": "hips", "translation": [0, 1, 0], "children": [2]},
            {"name": "spine", "translation": [0, 0.5, 0]},
            {"name": "body", "mesh": 0, "skin": 0},
            {"name": "lamp", "translation": [0.5, 2, 0]},
        ],
        "meshes": [{"name": "triangle", "weights": [0], "primitives": [{
            "attributes": {"POSITION": pos, "JOINTS_0": joints, "WEIGHTS_0": weights},
            "targets": [{"POSITION": delta}]}]}],
        "skins": [{"joints": [1, 2], "inverseBindMatrices": ibm_acc, "skeleton": 1}],
        "animations": [
            {"name": "wave",
             "samplers": [{"input": t01, "output": hips_t},
                          {"input": t_morph, "output": morph_w},
                          {"input": t01, "output": lamp_t}],
             "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}},
                          {"sampler": 1, "target": {"node": 3, "path": "weights"}},
                          {"sampler": 2, "target": {"node": 4, "path": "translation"}}]},
        ],
        "accessors": b.accessors,
        "bufferViews": b.views,
    }
    return dict(doc, buffers=[{"byteLength": len(b.bin), "uri": data_uri(bytes(b.bin))}])


def png_2x2():
    raw = bytes([0, 255, 0, 0, 0, 255, 0]) + bytes([0, 0, 0, 255, 255, 255, 255])

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    header = struct.pack(">IIBBBBB", 2, 2, 8, 2, 0, 0, 0)  # 2x2, 8 bits, RGB
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw)) +
            chunk(b"IEND", b""))


def textured_document(image_bytes):
    b = Builder()
    pos = b.add([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0], "VEC3", 4, min_max=True, target=34962)
    normals = b.add([0, 0, 1] * 4, "VEC3", 4, target=34962)
    uvs = b.add([0, 1, 1, 1, 1, 0, 0, 0], "VEC2", 4, target=34962)
    joints = b.add_bytes(struct.pack("<16H", 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0),
                         5123, "VEC4", 4, 34962)
    weights = b.add_bytes(bytes([255, 0, 0, 0] * 4), 5121, "VEC4", 4, 34962)
    b.accessors[weights]["normalized"] = True
    indices = b.add_bytes(struct.pack("<6H", 0, 1, 2, 0, 2, 3), 5123, "SCALAR", 6, 34963)
    ibm = b.add([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1,
                 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1], "MAT4", 2)
    times = b.add([0.0, 1.0], "SCALAR", 2, min_max=True)
    bend = b.add([0, 0, 0, 1] + quat((0, 0, 1), 90), "VEC4", 2)
    doc = {
        "asset": {"version": "2.0", "generator": "make_fixtures.py"},
        "scene": 0,
        "scenes": [{"nodes": [0, 2]}],
        "nodes": [
            {"name": "base", "children": [1]},
            {"name": "tip", "translation": [0, 1, 0]},
            {"name": "quad", "mesh": 0, "skin": 0},
        ],
        "meshes": [{"name": "quad", "primitives": [{
            "attributes": {"POSITION": pos, "NORMAL": normals, "TEXCOORD_0": uvs,
                           "JOINTS_0": joints, "WEIGHTS_0": weights},
            "indices": indices, "material": 0}]}],
        "materials": [{"name": "paint", "pbrMetallicRoughness": {
            "baseColorFactor": [1, 0.5, 0.25, 1], "baseColorTexture": {"index": 0}}}],
        "textures": [{"source": 0, "sampler": 0}],
        "samplers": [{"wrapS": 33071, "wrapT": 33071}],
        "images": [{"uri": "data:image/png;base64," + base64.b64encode(image_bytes).decode()}],
        "skins": [{"joints": [0, 1], "inverseBindMatrices": ibm}],
        "animations": [{"name": "bend", "samplers": [{"input": times, "output": bend}],
                        "channels": [{"sampler": 0, "target": {"node": 1, "path": "rotation"}}]}],
        "accessors": b.accessors,
        "bufferViews": b.views,
    }
    return dict(doc, buffers=[{"byteLength": len(b.bin), "uri": data_uri(bytes(b.bin))}])


def data_uri(data):
    return "data:application/octet-stream;base64," + base64.b64encode(data).decode()


def write_json(name, doc):
    with open(os.path.join(HERE, name), "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


def glb(doc, data):
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    data = data + b"\0" * (-len(data) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text
    body += struct.pack("<II", len(data), 0x004E4942) + data
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def main():
    doc, data = skinned_document()
    embedded = dict(doc, buffers=[{"byteLength": len(data), "uri": data_uri(data)}])
    write_json("skinned.gltf", embedded)
    write_json("skinned_external.gltf",
               dict(doc, buffers=[{"byteLength": len(data), "uri": "skinned_external.bin"}]))
    with open(os.path.join(HERE, "skinned_external.bin"), "wb") as f:
        f.write(data)
    binary = glb(dict(doc, buffers=[{"byteLength": len(data)}]), data)
    with open(os.path.join(HERE, "skinned.glb"), "wb") as f:
        f.write(binary)
    with open(os.path.join(HERE, "truncated.glb"), "wb") as f:
        f.write(binary[: len(binary) // 2])  # the header still claims the full length
    with open(os.path.join(HERE, "bad_json.gltf"), "w") as f:
        f.write('{"asset": {"version": "2.0"}, "nodes": [{"name": "a",}\n')

    beyond = json.loads(json.dumps(embedded))
    beyond["accessors"][doc["animations"][0]["samplers"][0]["output"]]["count"] = 1000
    write_json("accessor_beyond_buffer.gltf", beyond)
    bad_sampler = json.loads(json.dumps(embedded))
    bad_sampler["animations"][0]["channels"][1]["sampler"] = 7
    write_json("bad_sampler.gltf", bad_sampler)
    interpolation = json.loads(json.dumps(embedded))
    interpolation["animations"][0]["samplers"][1]["interpolation"] = "QUADRATIC"
    write_json("unsupported_interpolation.gltf", interpolation)
    write_json("no_nodes.gltf", {"asset": {"version": "2.0"}, "scenes": [{"nodes": []}]})
    write_json("node_cycle.gltf", {"asset": {"version": "2.0"}, "nodes": [
        {"name": "a", "children": [1]}, {"name": "b", "children": [0]}]})

    b = Builder()
    times = b.add([0.0, 1.0], "SCALAR", 2, min_max=True)
    rotations = b.add([0, 0, 0, 1] + quat((1, 0, 0), 90), "VEC4", 2)
    tree = {
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "root", "translation": [0, 2, 0], "children": [1]},
                  {"name": "child", "translation": [0, 1, 0], "children": [2]},
                  {"name": "tip", "translation": [0, 1, 0]}],
        "animations": [{"name": "nod", "samplers": [{"input": times, "output": rotations}],
                        "channels": [{"sampler": 0, "target": {"node": 1, "path": "rotation"}}]}],
        "accessors": b.accessors, "bufferViews": b.views,
        "buffers": [{"byteLength": len(b.bin), "uri": data_uri(bytes(b.bin))}],
    }
    write_json("node_tree.gltf", tree)
    write_json("morph_prop.gltf", morph_prop_document())

    write_json("textured_skin.gltf", textured_document(png_2x2()))
    write_json("textured_bad_image.gltf", textured_document(b"this is not a PNG file"))
    no_weights = json.loads(json.dumps(embedded))
    del no_weights["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"]
    write_json("skin_no_weights.gltf", no_weights)
    bad = json.loads(json.dumps(doc))
    # Vertex 2 on joint 9 of the 3-joint skin, with weight.
    data_bad = bytearray(data)
    view = doc["bufferViews"][doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"]
                                              ["JOINTS_0"]]["bufferView"]]
    data_bad[view["byteOffset"] + 8] = 9
    write_json("skin_bad_joint.gltf",
               dict(bad, buffers=[{"byteLength": len(data_bad), "uri": data_uri(bytes(data_bad))}]))


if __name__ == "__main__":
    main()
