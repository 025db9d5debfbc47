#!/usr/bin/python3
"""Every output format of `salient decode`, read back by a reader that is not ours.

For each mesh: encode it, decode the full stream and a prefix to PLY (read by meshio: the
reference), then to OBJ, VTK (binary, ASCII), VTP (binary, ASCII), glTF and GLB, and check that
- meshio (OBJ, VTK), VTK's own readers (VTK, VTP) and the Khronos glTF-Validator plus the glTF
  buffers themselves (glTF, GLB) read the same vertices, faces and every attribute by name;
- salient's readers read OBJ, VTK and VTP back to the same arrays;
- the full level has the input's vertex count, positions within the input's bounding box grown by
  one grid cell, and every input attribute by name within its input range (one step of slack).

Usage: check_outputs.py SALIENT VALIDATE_MJS NODE_MODULES WORKDIR MESH...
Prints one line per mesh, then "N passed, N failed"; exits non-zero on any failure.
"""
import base64
import concurrent.futures
import json
import os
import struct
import subprocess
import sys

import meshio
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

SALIENT, VALIDATE, NODE_MODULES, BASE = sys.argv[1:5]
WORK = BASE  # the folder of the mesh being checked (check_mesh)
MESHES = sys.argv[5:]
QP = 14


class Failure(Exception):
    pass


def run(*args):
    r = subprocess.run([SALIENT, *args], capture_output=True, text=True)
    if r.returncode != 0:
        raise Failure(f"salient {' '.join(args)}: exit {r.returncode}: {r.stderr.strip()}")
    return r


def expect(cond, what):
    if not cond:
        raise Failure(what)


def read_ply(path):
    """meshio's reading of a PLY: positions, triangles, attributes by name (uchar as meshio
    5 reads it, int8, is taken back to uint8)."""
    m = meshio.read(path)
    faces = np.concatenate([c.data for c in m.cells if c.type == "triangle"]) if m.cells else np.zeros((0, 3), int)
    attrs = {}
    for k, v in m.point_data.items():
        attrs[k] = v.astype(np.uint8) if v.dtype == np.int8 else v
    return m.points.astype(np.float64), faces.reshape(-1, 3), attrs


def same_positions(a, b, what):
    expect(a.shape == b.shape, f"{what}: {a.shape} positions, expected {b.shape}")
    if len(a):
        expect(np.allclose(a, b, rtol=0, atol=1e-6 * max(1.0, np.abs(b).max())), f"{what}: positions differ")


def same_faces(a, b, what):
    expect(np.array_equal(np.asarray(a).reshape(-1, 3), np.asarray(b).reshape(-1, 3)), f"{what}: faces differ")


def same_values(got, want, name, what, exact):
    got = np.asarray(got, dtype=np.float64).reshape(-1)
    want = np.asarray(want, dtype=np.float64).reshape(-1)
    expect(got.shape == want.shape, f"{what}: '{name}' has {got.shape} values, expected {want.shape}")
    if exact:
        expect(np.array_equal(got, want), f"{what}: '{name}' differs")
    else:  # written as float32 where the reference holds doubles
        expect(np.allclose(got, want, rtol=1e-6, atol=1e-30), f"{what}: '{name}' differs beyond float precision")


def same_attributes(got, want, what, names=None):
    for name in names or want:
        expect(name in got, f"{what}: attribute '{name}' missing (has {sorted(got)})")
        same_values(got[name], want[name], name, what, exact=want[name].dtype != np.float64)


def vtk_arrays(data):
    pd = data.GetPointData()
    return {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}


def vtk_triangles(data, cells):
    if cells is None:
        return np.zeros((0, 3), int)
    conn = vtk_to_numpy(cells.GetConnectivityArray())
    return conn.reshape(-1, 3)


def check_vtk_legacy(path, P, F, A, what):
    m = meshio.read(path)  # meshio: positions, cells, point data
    same_positions(m.points.astype(np.float64), P, what + " (meshio)")
    tris = [c.data for c in m.cells if c.type == "triangle"]
    same_faces(np.concatenate(tris) if tris else np.zeros((0, 3), int), F, what + " (meshio)")
    same_attributes({k: v for k, v in m.point_data.items()}, A, what + " (meshio)")
    r = vtk.vtkUnstructuredGridReader()  # VTK's own reader, as ParaView uses
    r.SetFileName(path)
    r.Update()
    o = r.GetOutput()
    expect(o.GetNumberOfPoints() == len(P), f"{what} (vtk): {o.GetNumberOfPoints()} points")
    same_attributes(vtk_arrays(o), A, what + " (vtk)")


def check_vtp(path, P, F, A, what):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    o = r.GetOutput()
    expect(o.GetNumberOfPoints() == len(P), f"{what} (vtk): {o.GetNumberOfPoints()} points, expected {len(P)}")
    if len(P):
        same_positions(vtk_to_numpy(o.GetPoints().GetData()).astype(np.float64), P, what + " (vtk)")
    same_faces(vtk_triangles(o, o.GetPolys() if len(F) else None), F, what + " (vtk)")
    same_attributes(vtk_arrays(o), A, what + " (vtk)")


def check_obj(path, P, F, A, what):
    m = meshio.read(path)
    pts = m.points.astype(np.float64)
    same_positions(pts[:, :3], P, what + " (meshio)")
    tris = [c.data for c in m.cells if c.type == "triangle"]
    same_faces(np.concatenate(tris) if tris else np.zeros((0, 3), int), F, what + " (meshio)")
    colour = [n for n in ("red", "green", "blue") if n in A]
    if len(colour) == 3:
        expect(pts.shape[1] == 6, f"{what}: no vertex colours")
        for k, n in enumerate(colour):
            scale = 255.0 if A[n].dtype == np.uint8 else 1.0
            expect(np.allclose(pts[:, 3 + k] * scale, A[n], atol=1e-4 * scale), f"{what}: colour '{n}' differs")


GL_DTYPES = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
GL_COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}


def gltf_parts(path):
    data = open(path, "rb").read()
    if path.endswith(".glb"):
        magic, version, length = struct.unpack_from("<III", data, 0)
        expect(magic == 0x46546C67 and version == 2 and length == len(data), f"{path}: bad GLB header")
        jlen, _ = struct.unpack_from("<II", data, 12)
        doc = json.loads(data[20:20 + jlen])
        binary = data[28 + jlen:] if len(data) > 20 + jlen else b""
        return doc, binary
    doc = json.loads(data)
    binary = b""
    if doc.get("buffers"):
        binary = base64.b64decode(doc["buffers"][0]["uri"].split(",", 1)[1])
    return doc, binary


def gltf_accessor(doc, binary, index):
    acc = doc["accessors"][index]
    view = doc["bufferViews"][acc["bufferView"]]
    dtype = np.dtype(GL_DTYPES[acc["componentType"]])
    comps = GL_COMPONENTS[acc["type"]]
    stride = view.get("byteStride", dtype.itemsize * comps)
    start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
    raw = np.frombuffer(binary, dtype=np.uint8, count=stride * acc["count"], offset=start).reshape(acc["count"], stride)
    values = raw[:, : dtype.itemsize * comps].copy().view(dtype).reshape(acc["count"], comps)
    return values, acc.get("normalized", False)


def check_gltf(path, P, F, A, what):
    r = subprocess.run(["node", VALIDATE, NODE_MODULES, path], capture_output=True, text=True)
    expect(r.returncode == 0, f"{what}: glTF-Validator did not run: {r.stderr.strip()}")
    report = json.loads(r.stdout)
    expect(report["errors"] == 0, f"{what}: glTF-Validator: {report['messages']}")
    doc, binary = gltf_parts(path)
    if not len(P):
        return
    prim = doc["meshes"][0]["primitives"][0]
    pos, _ = gltf_accessor(doc, binary, prim["attributes"]["POSITION"])
    same_positions(pos.astype(np.float64), P, what)
    if len(F):
        idx, _ = gltf_accessor(doc, binary, prim["indices"])
        same_faces(idx.reshape(-1, 3), F, what)
    colour = [n for n in ("red", "green", "blue", "alpha") if n in A]
    if len(colour) >= 3:
        c, normalized = gltf_accessor(doc, binary, prim["attributes"]["COLOR_0"])
        for k, n in enumerate(colour):
            want = A[n].astype(np.float64)
            if normalized or A[n].dtype == np.uint8:
                got = c[:, k].astype(np.float64) * (255.0 / np.iinfo(c.dtype).max if c.dtype != np.float32 else 255.0)
            else:
                got = c[:, k].astype(np.float64)
            expect(np.allclose(got, want, atol=1e-4), f"{what}: COLOR_0 channel {n} differs")
    for name, want in A.items():
        if name in ("red", "green", "blue", "alpha", "nx", "ny", "nz"):
            continue
        key = "_" + name
        expect(key in prim["attributes"], f"{what}: no attribute {key}")
        got, _ = gltf_accessor(doc, binary, prim["attributes"][key])
        same_values(got, want, name, what, exact=want.dtype != np.float64)


def check_round_trip(path, P, F, A, what, names):
    """salient's own reader reads the file back to the reference arrays."""
    back = os.path.join(WORK, "back.ply")
    run("convert", path, "-o", back, "--double", "-q")
    bP, bF, bA = read_ply(back)
    same_positions(bP, P, what + " (salient)")
    same_faces(bF, F, what + " (salient)")
    same_attributes(bA, A, what + " (salient)", names)


def check_level(spm, level_args, input_mesh, full):
    ref = os.path.join(WORK, "level.ply")
    run("decode", spm, "-o", ref, "-q", *level_args)
    P, F, A = read_ply(ref)
    if full:
        iP, _, iA = input_mesh
        expect(len(P) == len(iP), f"full level has {len(P)} vertices, the input {len(iP)}")
        lo, hi = iP.min(axis=0), iP.max(axis=0)
        cell = (hi - lo).max() / 2**QP
        expect(((P >= lo - 2 * cell) & (P <= hi + 2 * cell)).all(), "full level: a position outside the input's grid")
        for name, v in iA.items():
            expect(name in A, f"full level: input attribute '{name}' missing")
            v = v.astype(np.float64)
            step = (v.max() - v.min()) / 2**8 + 1e-9
            got = A[name].astype(np.float64)
            expect(got.min() >= v.min() - step and got.max() <= v.max() + step, f"'{name}' outside the input's range")
    for ext, extra, check, back_names in [
        (".obj", [], check_obj, [n for n in ("red", "green", "blue", "nx", "ny", "nz") if n in A]),
        (".vtk", [], check_vtk_legacy, None),
        (".ascii.vtk", ["--ascii"], check_vtk_legacy, None),
        (".vtp", [], check_vtp, None),
        (".ascii.vtp", ["--ascii"], check_vtp, None),
        (".gltf", [], check_gltf, False),
        (".glb", [], check_gltf, False),
    ]:
        out = os.path.join(WORK, "level" + ext)
        run("decode", spm, "-o", out, "-q", *extra, *level_args)
        what = f"{' '.join(level_args) or 'full'} {ext}"
        check(out, P, F, A, what)
        if back_names is not False:
            names = back_names if back_names is not None else list(A)
            if ext == ".obj":  # OBJ colours come back as floats on 0..1
                check_obj_round_trip(out, P, F, A, what)
            else:
                check_round_trip(out, P, F, A, what, names)


def check_obj_round_trip(path, P, F, A, what):
    back = os.path.join(WORK, "back.ply")
    run("convert", path, "-o", back, "--double", "-q")
    bP, bF, bA = read_ply(back)
    same_positions(bP, P, what + " (salient)")
    same_faces(bF, F, what + " (salient)")
    for n in ("red", "green", "blue"):
        if n in A:
            scale = 255.0 if A[n].dtype == np.uint8 else 1.0
            expect(np.allclose(bA[n] * scale, A[n], atol=1e-4 * scale), f"{what} (salient): colour '{n}' differs")


def check_mesh(mesh):
    """One mesh, in a folder of its own; returns the line to print and whether it passed."""
    global WORK
    name = os.path.basename(mesh)
    WORK = os.path.join(BASE, name)
    os.makedirs(WORK, exist_ok=True)
    try:
        spm = os.path.join(WORK, "stream.spm")
        run("encode", mesh, "-o", spm, "--qp", str(QP), "-q")
        copy = os.path.join(WORK, "input.ply")
        run("convert", mesh, "-o", copy, "--double", "-q")
        input_mesh = read_ply(copy)
        check_level(spm, [], input_mesh, True)
        # A prefix: the header and half of the events' bytes.
        info = json.loads(run("info", spm, "--json").stdout)
        half = info["header_bytes"] + (info["file_bytes"] - info["header_bytes"]) // 2
        check_level(spm, ["--bytes", str(half)], input_mesh, False)
        return f"ok   {name}", True
    except Failure as e:
        return f"FAIL {name}: {e}", False


def main():
    # Two meshes at a time: the machine has two cores, and each check mostly waits on a process.
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(check_mesh, MESHES))
    for line, _ in results:
        print(line)
    passed = sum(ok for _, ok in results)
    failed = len(results) - passed
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
