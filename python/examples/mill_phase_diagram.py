# %% [markdown]
# # A phase diagram of the zone model, on a local Dask cluster
#
# Couzin et al. (2002) found that a school swarms, mills or swims in parallel depending
# on the widths of its zones of orientation (Δr_o) and attraction (Δr_a). This sweeps
# both for the mill scene, spreads the runs over a Dask cluster of worker processes on
# this machine, and draws the group's rotation M and polarisation P over the two widths.
# Run it as a script (`python mill_phase_diagram.py`) or cell by cell in an editor that
# reads `# %%` cells.

# %%
import os
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from distributed import Client, LocalCluster

import shoal

ROOT = Path(__file__).resolve().parents[2]
# Small enough to run in a minute or two; raise STEPS and the grid for a real study.
QUICK = os.environ.get("SHOAL_EXAMPLE_QUICK") == "1"
WORKERS = int(os.environ.get("SHOAL_EXAMPLE_WORKERS", "2"))
STEPS = 300 if QUICK else 1500
ORIENTATION = [0.0, 2.0, 6.0] if QUICK else [0.0, 1.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0]
ATTRACTION = [2.0, 14.0] if QUICK else [2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0]

# %% Load the scene and check it
scene = shoal.load_scene(ROOT / "species/schooling/scenes/mill.toml")
errors = [f for f in shoal.validate(ROOT / "species/schooling") if f.severity == "error"]
assert not errors, errors

# %% Sweep on a local cluster (loopback only), then draw
# Worker processes import this file again: what runs only here sits under the guard.
if __name__ == "__main__":
    vary = {
        "couzin_mill.behaviours.school.orientation": ORIENTATION,
        "couzin_mill.behaviours.school.attraction": ATTRACTION,
    }
    with LocalCluster(n_workers=WORKERS, threads_per_worker=1, host="127.0.0.1", dashboard_address=None) as cluster, Client(cluster) as client:
        start = time.perf_counter()
        rows = shoal.sweep(scene, vary, replicates=1, steps=STEPS, client=client)
        print(f"{len(rows)} runs on {len(client.scheduler_info()['workers'])} workers in {time.perf_counter() - start:.1f} s")

    # %% The phase diagram
    table = rows.pivot_table(
        index="couzin_mill.behaviours.school.attraction",
        columns="couzin_mill.behaviours.school.orientation",
        values=["couzin_mill_rotation", "couzin_mill_polarisation"],
    )
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for ax, (measure, title) in zip(axes, [("couzin_mill_rotation", "rotation M"), ("couzin_mill_polarisation", "polarisation P")]):
        grid = table[measure]
        image = ax.imshow(grid.values, origin="lower", vmin=0, vmax=1, cmap="viridis", aspect="auto")
        ax.set_xticks(range(len(grid.columns)), [f"{v:g}" for v in grid.columns])
        ax.set_yticks(range(len(grid.index)), [f"{v:g}" for v in grid.index])
        ax.set_xlabel("zone of orientation Δr_o")
        ax.set_ylabel("zone of attraction Δr_a")
        ax.set_title(title)
        fig.colorbar(image, ax=ax)
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("mill_phase_diagram.png")
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")
