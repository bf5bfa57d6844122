"""`simulate` and `sweep` from Python give the command line's rows: the same columns
and the same values, read from the same text; a sweep spread over a Dask cluster of two
worker processes (on loopback) gives them too."""

from pathlib import Path

import pandas as pd
import pytest

import shoal
from conftest import run

MILL = "species/scenes/default.toml"
VARY = {"neon_tetra.perception.range": [3.0, 5.0], "scene.world.size.0": [30.0, 40.0]}


def test_simulate_gives_the_cli_trajectories_and_metrics(root: Path, shoal_bin: str, tmp_path: Path):
    run(shoal_bin, "simulate", MILL, "--steps", "120", "--every", "20", "--seed", "11",
        "--out", str(tmp_path), cwd=root)
    scene = shoal.load_scene(root / MILL)
    trajectories, metrics = shoal.simulate(scene, 120, every=20, seed=11)
    pd.testing.assert_frame_equal(trajectories, pd.read_csv(tmp_path / "trajectories.csv"), check_exact=True)
    pd.testing.assert_frame_equal(metrics, pd.read_csv(tmp_path / "metrics.csv"), check_exact=True)
    assert len(trajectories) > 100 and set(trajectories["step"]) == {20, 40, 60, 80, 100, 120}


def cli_sweep(root: Path, shoal_bin: str, out: Path) -> pd.DataFrame:
    args = [shoal_bin, "sweep", MILL, "--replicates", "2", "--steps", "60", "--every", "5", "--out", str(out)]
    for key, values in VARY.items():
        args += ["--vary", f"{key}={','.join(str(v) for v in values)}"]
    run(*args, cwd=root)
    return pd.read_csv(out / "sweep.csv")


def test_sweep_here_and_on_a_local_dask_cluster_give_the_cli_rows(root: Path, shoal_bin: str, tmp_path: Path):
    distributed = pytest.importorskip("distributed")
    expected = cli_sweep(root, shoal_bin, tmp_path)
    scene = shoal.load_scene(root / MILL)
    here = shoal.sweep(scene, VARY, replicates=2, steps=60, every=5)
    pd.testing.assert_frame_equal(here, expected, check_exact=True)
    assert len(here) == 8 and list(here["run"]) == list(range(8))
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        assert all(addr.startswith("tcp://127.0.0.1:") for addr in client.scheduler_info()["workers"])
        spread = shoal.sweep(scene, VARY, replicates=2, steps=60, every=5, client=client)
        ran_on = client.run(lambda: __import__("os").getpid())
    assert len(ran_on) == 2, "two worker processes"
    pd.testing.assert_frame_equal(spread, expected, check_exact=True)


def test_a_scene_edited_before_a_dask_sweep_is_edited_on_the_workers_too(root: Path):
    distributed = pytest.importorskip("distributed")
    scene = shoal.load_scene(root / MILL)
    scene.set("neon_tetra.body.max_speed", 3.0)
    vary = {"neon_tetra.perception.range": [4.0]}
    here = shoal.sweep(scene, vary, steps=40, every=5)
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        spread = shoal.sweep(scene, vary, steps=40, every=5, client=client)
    pd.testing.assert_frame_equal(spread, here, check_exact=True)
    plain = shoal.sweep(shoal.load_scene(root / MILL), vary, steps=40, every=5)
    assert not plain.equals(here), "the edit changed the runs"
