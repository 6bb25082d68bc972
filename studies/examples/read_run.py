#!/usr/bin/env python3
"""Load a flipmhd run directory with numpy and plot one snapshot with matplotlib.

    python3 studies/examples/read_run.py runs/rt-flip --field rho --snapshot -1 --out rho.png

A run directory holds history.csv (one row per step or output interval), summary.json,
scene.toml and snapshots/NN_tT/ with one .npy file per field: cell fields (rho, p, eint,
vorticity, bx, by, bz, mx, my, mz, cell_x, cell_y) of shape (ny, nx), vertex fields (x, y,
ux, uy, uz, vmass, az) of shape (ny or ny + 1, nx or nx + 1: a periodic axis has no repeated
last vertex) and, for FLIP, particle_* arrays of one value per particle.
"""
import argparse
import json
import os

import numpy as np


def load_run(path):
    """history (a numpy structured array), summary (a dict) and the snapshots, in order, as
    (name, {field: array})."""
    history = np.genfromtxt(os.path.join(path, "history.csv"), delimiter=",", names=True)
    with open(os.path.join(path, "summary.json")) as f:
        summary = json.load(f)
    root = os.path.join(path, "snapshots")
    snapshots = []
    for name in sorted(os.listdir(root)):
        d = os.path.join(root, name)
        fields = {f[:-4]: np.load(os.path.join(d, f)) for f in sorted(os.listdir(d)) if f.endswith(".npy")}
        snapshots.append((name, fields))
    return history, summary, snapshots


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", help="run directory")
    parser.add_argument("--field", default="rho", help="cell field to plot (default rho)")
    parser.add_argument("--snapshot", type=int, default=-1, help="snapshot index (default the last)")
    parser.add_argument("--out", default=None, help="PNG to write (default RUN/FIELD.png)")
    args = parser.parse_args()

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    history, summary, snapshots = load_run(args.run)
    name, fields = snapshots[args.snapshot]
    field = fields[args.field]
    print(f"{summary['scene']} ({summary['method']}): {len(history)} history rows, {len(snapshots)} snapshots, "
          f"status {summary['status']}")
    print(f"{args.field} at {name}: shape {field.shape}, min {field.min()!r}, max {field.max()!r}")

    fig, (ax, ax_e) = plt.subplots(1, 2, figsize=(11, 4.5))
    mesh = ax.pcolormesh(fields["cell_x"], fields["cell_y"], field, shading="nearest")
    ax.set_aspect("equal")
    ax.set_xlabel("x (code units)")
    ax.set_ylabel("y (code units)")
    ax.set_title(f"{args.field}, {name}")
    fig.colorbar(mesh, ax=ax, label=f"{args.field} (code units)")
    ax_e.plot(history["t"], history["e_tot"] - history["e_tot"][0], label="total energy")
    ax_e.set_xlabel("t (code units)")
    ax_e.set_ylabel("E(t) - E(0) (code units)")
    ax_e.legend()
    fig.tight_layout()
    out = args.out or os.path.join(args.run, f"{args.field}.png")
    fig.savefig(out, dpi=100)
    print(out)


if __name__ == "__main__":
    main()
