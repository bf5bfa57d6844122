"""A fit from Python measures its grid on a Dask cluster (on loopback) exactly as it
does here, and finds the same values."""

from pathlib import Path

import numpy as np
import pytest

import shoal

KEY = "couzin_mill.behaviours.school.orientation"


def small_fit(root: Path, client=None) -> dict:
    scene = shoal.load_scene(str(root / "species/schooling/scenes/lab_tank.toml"))
    scene.set("scene.population.0.count", 12)
    data_scene = shoal.load_scene(str(root / "species/schooling/scenes/lab_tank.toml"))
    data_scene.set("scene.population.0.count", 12)
    data_scene.set(KEY, 3.0)
    trajectories, _ = shoal.simulate(data_scene, steps=120, every=2)
    xyz = trajectories.pivot_table(index="step", columns="fish", values=["x", "z", "y"])
    # Shoal's x and z are the plane, y is up: the file axes are x, z, y.
    positions = np.stack([xyz["x"].to_numpy(), xyz["z"].to_numpy(), xyz["y"].to_numpy()], axis=-1)
    tracks = shoal.Tracks(positions, frame_rate=5.0, body_length=0.4)
    return shoal.fit(
        scene, tracks, {KEY: (1.0, 5.0)}, grid=3, seeds=2, settle=20, frames=40,
        iterations=3, starts=1, three_d=True, client=client,
    )


def test_a_fit_on_a_local_dask_cluster_matches_the_fit_here(root: Path) -> None:
    distributed = pytest.importorskip("distributed")
    here = small_fit(root)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        assert all(addr.startswith("tcp://127.0.0.1:") for addr in client.scheduler_info()["workers"])
        there = small_fit(root, client)
        assert len(client.run(lambda: __import__("os").getpid())) == 2, "two worker processes"
    grid_here = here["trials"][here["trials"]["stage"] == "grid"]
    grid_there = there["trials"][there["trials"]["stage"] == "grid"]
    assert list(grid_here[KEY]) == [1.0, 3.0, 5.0]
    assert list(grid_here["distance"]) == list(grid_there["distance"]), "bit for bit, wherever measured"
    assert here["values"] == there["values"]
    assert 1.0 <= here["values"][KEY] <= 5.0
    assert (here["trials"]["stage"] == "local").any(), "the local stage ran"
