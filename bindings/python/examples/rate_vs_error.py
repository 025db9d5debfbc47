#!/usr/bin/python3
"""Rate against error of salient's prefixes, with meshio and matplotlib.

Reads a mesh with meshio, encodes it with salient, decodes prefixes of growing size, and plots the
error of each level (RMS and largest distance from a sample of the original vertices to the nearest
vertex of the level, relative to the bounding-box diagonal) against its rate in bits per vertex of
the full mesh. Usage: rate_vs_error.py MESH [OUT.png]   (PYTHONPATH: the folder of the module)
"""
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt
import meshio
import numpy as np

import salient


def nearest_distances(points, level, chunk=512):
    """Distance from each of `points` to the nearest of `level` (numpy only, by chunks)."""
    out = np.empty(len(points))
    for i in range(0, len(points), chunk):
        d = ((points[i:i + chunk, None, :] - level[None, :, :]) ** 2).sum(axis=2)
        out[i:i + chunk] = np.sqrt(d.min(axis=1))
    return out


def main():
    path = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else "rate_vs_error.png"
    mesh = meshio.read(path)
    positions = mesh.points[:, :3].astype(np.float64)
    tris = [c.data for c in mesh.cells if c.type == "triangle"]
    faces = np.concatenate(tris) if tris else np.zeros((0, 3), np.int64)
    data = salient.encode(positions, faces)  # geometry and connectivity only
    n = len(positions)
    diagonal = np.linalg.norm(positions.max(axis=0) - positions.min(axis=0))
    sample = positions[np.random.default_rng(0).choice(n, size=min(n, 2000), replace=False)]

    rates, rms, worst = [], [], []
    for bpv in (0.5, 1, 2, 4, 8, 16, 8.0 * len(data) / n):
        level, _, _ = salient.decode(data, max_bytes=int(bpv * n / 8))
        d = nearest_distances(sample, level) / diagonal
        rates.append(bpv)
        rms.append(np.sqrt((d ** 2).mean()))
        worst.append(d.max())
        print(f"{bpv:6.2f} bpv: {len(level):7d} vertices, rms {rms[-1]:.2e}, max {worst[-1]:.2e}")

    plt.figure(figsize=(6, 4))
    plt.loglog(rates, rms, "o-", label="RMS")
    plt.loglog(rates, worst, "s--", label="largest")
    plt.xlabel("bits per vertex of the full mesh")
    plt.ylabel("distance to the nearest vertex / diagonal")
    plt.title(f"salient prefixes of {path.split('/')[-1]}")
    plt.legend()
    plt.grid(True, which="both", alpha=0.3)
    plt.tight_layout()
    plt.savefig(out, dpi=100)
    print(f"-> {out}")


if __name__ == "__main__":
    main()
