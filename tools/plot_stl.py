#!/usr/bin/python3
"""Render binary STL files (e.g. from `abrade shape --out`) side by side, flat-shaded, to a PNG.

Usage: plot_stl.py OUT.png FILE.stl [FILE.stl ...]
Each file may be given as FILE.stl=LABEL to set its caption.
"""

import struct
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: CI and the build machines have no display
import matplotlib.pyplot as plt
import numpy as np
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

# One record per triangle: normal, three corners (float32), attribute (uint16).
RECORD = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])


def read_stl(path):
    data = Path(path).read_bytes()
    (count,) = struct.unpack("<I", data[80:84])
    if len(data) != 84 + 50 * count:
        sys.exit(f"{path}: {len(data)} bytes; expected a binary STL of {count} triangles")
    records = np.frombuffer(data[84:], dtype=RECORD, count=count)
    return records["normal"], records["corners"]


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    target = Path(sys.argv[1])
    items = [arg.split("=", 1) if "=" in arg else (arg, Path(arg).stem) for arg in sys.argv[2:]]
    light = np.array([0.35, -0.45, 0.82])
    light /= np.linalg.norm(light)
    fig = plt.figure(figsize=(2.6 * len(items), 2.8))
    for i, (path, label) in enumerate(items):
        normals, corners = read_stl(path)
        # Flat shading with a little ambient light; faces turned away stay visible, darker.
        shade = 0.3 + 0.7 * np.clip(normals @ light, 0.0, 1.0)
        colours = np.column_stack([0.78 * shade, 0.74 * shade, 0.68 * shade, np.ones_like(shade)])
        ax = fig.add_subplot(1, len(items), i + 1, projection="3d")
        ax.add_collection3d(Poly3DCollection(corners, facecolors=colours, edgecolors=colours, linewidths=0.2))
        half = 0.55 * np.abs(corners).max()
        for setter in (ax.set_xlim, ax.set_ylim, ax.set_zlim):
            setter(-half, half)
        ax.set_box_aspect((1, 1, 1))
        ax.view_init(elev=28, azim=-58)
        ax.set_axis_off()
        ax.set_title(label, fontsize=9)
    fig.tight_layout()
    target.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(target, dpi=72)
    print(f"wrote {target}")


if __name__ == "__main__":
    main()
