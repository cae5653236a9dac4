#!/usr/bin/python3
"""Render a surface mesh (binary STL) and the clump template fitted to it side by side.

Usage: plot_clump.py OUT.png MESH.stl TEMPLATE.txt
TEMPLATE.txt is an abrade clump template (docs/clump-template-format.md).
"""

import sys

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt
import numpy as np
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from plot_stl import read_stl


def read_template(path):
    spheres = []
    for line in open(path):
        fields = line.split()
        if not fields or fields[0].startswith("#") or "=" in line:
            continue
        spheres.append([float(v) for v in fields])
    return np.array(spheres)


def centred(corners):
    return corners - corners.reshape(-1, 3).mean(axis=0)


def main():
    out, mesh_path, template_path = sys.argv[1:4]
    _, corners = read_stl(mesh_path)
    corners = centred(corners)
    spheres = read_template(template_path)
    extent = np.abs(corners).max()
    fig = plt.figure(figsize=(9, 4.2), dpi=100)
    light = np.array([0.4, -0.5, 0.75]) / np.linalg.norm([0.4, -0.5, 0.75])

    ax = fig.add_subplot(1, 2, 1, projection="3d")
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    shade = 0.35 + 0.65 * np.clip(normals @ light, 0, 1)
    ax.add_collection3d(Poly3DCollection(corners, facecolors=np.outer(shade, [0.72, 0.68, 0.6]),
                                         edgecolor="none"))
    ax.set_title(f"surface mesh ({len(corners)} triangles)", fontsize=10)

    ax2 = fig.add_subplot(1, 2, 2, projection="3d")
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 16), np.linspace(0, np.pi, 9))
    unit = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)], axis=-1)
    shade = 0.35 + 0.65 * np.clip(unit @ light, 0, 1)
    for x, y, z, r in spheres:
        p = unit * r + [x, y, z]
        ax2.plot_surface(p[..., 0], p[..., 1], p[..., 2], facecolors=plt.cm.copper(shade * 0.9),
                         linewidth=0, antialiased=False, shade=False)
    ax2.set_title(f"clump of {len(spheres)} spheres", fontsize=10)

    for a in (ax, ax2):
        a.set_xlim(-extent, extent), a.set_ylim(-extent, extent), a.set_zlim(-extent, extent)
        a.set_box_aspect((1, 1, 1))
        a.view_init(elev=28, azim=-58)
        a.set_axis_off()
    fig.tight_layout()
    fig.savefig(out)


if __name__ == "__main__":
    main()
