"""The Python module against the CLI, array by array, on the shared meshes (Debian's python3).

Environment: SALIENT (the CLI), SALIENT_MESHES (the shared meshes), WORK (a scratch folder);
the module is found on PYTHONPATH. Meshes absent: those tests are skipped.
"""
import os
import subprocess
import unittest

import meshio
import numpy as np

import salient

CLI = os.environ["SALIENT"]
MESHES = os.environ.get("SALIENT_MESHES", "")
WORK = os.environ["WORK"]
# Small and varied: colours with alpha and a scalar, OBJ colours (float), VTK vectors, VTP fields, a
# point cloud with normals, COFF colours.
SHARED = ["colored_airplane.ply", "monkey2.obj", "SurfaceVectors.vtk", "cowHead.vtp", "swirl_colorgradient.off",
          "color.ply"]


def cli(*args):
    subprocess.run([CLI, *args], check=True, capture_output=True)


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def read_ply(path):
    """meshio's reading of a PLY written by the CLI (meshio 5 reads uchar as int8: taken back)."""
    m = meshio.read(path)
    tris = [c.data for c in m.cells if c.type == "triangle"]
    faces = np.concatenate(tris).astype(np.uint32) if tris else np.zeros((0, 3), np.uint32)
    props = {k: (v.view(np.uint8) if v.dtype == np.int8 else v) for k, v in m.point_data.items()}
    return m.points.astype(np.float64), faces, props


class Shared(unittest.TestCase):
    def setUp(self):
        if not os.path.isdir(MESHES):
            self.skipTest("no shared meshes")

    def assert_same(self, got, want, what):
        gp, gf, ga = got
        wp, wf, wa = want
        np.testing.assert_allclose(gp, wp, rtol=0, atol=1e-6 * max(1.0, np.abs(wp).max() if len(wp) else 1), err_msg=what)
        np.testing.assert_array_equal(gf.reshape(-1, 3), wf.reshape(-1, 3), err_msg=what)
        self.assertEqual(sorted(ga), sorted(wa), what)
        for name in wa:
            self.assertEqual(ga[name].dtype.kind, wa[name].dtype.kind, f"{what}: {name} dtype")
            np.testing.assert_allclose(ga[name].astype(np.float64), wa[name].astype(np.float64), rtol=1e-6,
                                       err_msg=f"{what}: {name}")

    def test_decode_matches_cli(self):
        for name in SHARED:
            with self.subTest(mesh=name):
                spm = os.path.join(WORK, name + ".spm")
                cli("encode", os.path.join(MESHES, name), "-o", spm, "-q")
                data = read_bytes(spm)
                for prefix in (None, len(data) // 3):
                    out = os.path.join(WORK, name + ".ply")
                    cli("decode", spm, "-o", out, "-q", *(["--bytes", str(prefix)] if prefix else []))
                    self.assert_same(salient.decode(data, max_bytes=prefix), read_ply(out), f"{name} {prefix}")

    def test_encode_matches_cli(self):
        """Python's encode of the arrays the CLI reads gives the CLI's stream, byte for byte."""
        for name in SHARED:
            with self.subTest(mesh=name):
                copy = os.path.join(WORK, name + ".in.ply")
                cli("convert", os.path.join(MESHES, name), "-o", copy, "--double", "-q")
                positions, faces, props = read_ply(copy)
                spm = os.path.join(WORK, name + ".cli.spm")
                cli("encode", copy, "-o", spm, "-q", "--qp", "12")
                self.assertEqual(salient.encode(positions, faces, props, position_bits=12), read_bytes(spm))

    def test_progressive_decoder_matches_decode(self):
        spm = os.path.join(WORK, "air.spm")
        cli("encode", os.path.join(MESHES, "colored_airplane.ply"), "-o", spm, "-q")
        data = read_bytes(spm)
        d = salient.ProgressiveDecoder()
        self.assertFalse(d.has_header)
        counts = []
        for i in range(0, len(data), 4096):
            d.feed(data[i:i + 4096])
            counts.append(len(d.mesh()[0]))
        self.assertTrue(d.complete)
        self.assertEqual(counts, sorted(counts), "levels only grow")
        self.assertEqual(counts[-1], d.vertex_count)
        self.assert_same(d.mesh(), salient.decode(data), "progressive vs whole")


    def test_example_plots(self):
        example = os.path.join(os.path.dirname(__file__), "..", "..", "bindings", "python", "examples",
                               "rate_vs_error.py")
        png = os.path.join(WORK, "rate_vs_error.png")
        r = subprocess.run(["/usr/bin/python3", example, os.path.join(MESHES, "monkey2.obj"), png],
                           capture_output=True, text=True, env=os.environ)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(png, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")


class Generated(unittest.TestCase):
    def test_round_trip_exact_colours(self):
        rng = np.random.default_rng(7)
        n = 500
        positions = rng.random((n, 3))
        faces = np.array([[i, i + 1, i + 2] for i in range(0, n - 2, 3)], dtype=np.uint32)
        props = {name: rng.integers(0, 256, n).astype(np.uint8) for name in ("red", "green", "blue")}
        props["temperature"] = rng.random(n).astype(np.float32)
        p, f, a = salient.decode(salient.encode(positions, faces, props))
        self.assertEqual(len(p), n)
        self.assertEqual(a["red"].dtype, np.uint8)
        self.assertEqual(a["temperature"].dtype, np.float32)
        # Vertex order is the decoder's: compare the colours as a set of rows, exact (rgb8).
        got = sorted(map(tuple, np.stack([a["red"], a["green"], a["blue"]], 1).tolist()))
        want = sorted(map(tuple, np.stack([props["red"], props["green"], props["blue"]], 1).tolist()))
        self.assertEqual(got, want)

    def test_errors_carry_the_status_code(self):
        with self.assertRaises(salient.Error) as e:
            salient.decode(b"SPM")
        self.assertEqual(e.exception.code, "truncated")
        self.assertEqual(e.exception.exit_code, 4)
        with self.assertRaises(salient.Error) as e:
            salient.decode(b"not a stream at all, clearly")
        self.assertIn(e.exception.code, ("corrupt_data", "unsupported_version"))
        with self.assertRaises(salient.Error) as e:
            salient.encode(np.zeros((3, 3)), np.array([[0, 1, 5]]))
        self.assertEqual(e.exception.code, "invalid_argument")
        self.assertEqual(e.exception.exit_code, 2)
        with self.assertRaises(salient.Error) as e:
            salient.encode(np.zeros((3, 3)), np.array([[0, 1, 2]]), position_bits=99)
        self.assertEqual(e.exception.code, "invalid_argument")


if __name__ == "__main__":
    unittest.main()
