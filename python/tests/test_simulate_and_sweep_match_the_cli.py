"""`simulate` and `sweep` from Python give the command line's rows at full precision: the
same columns, the values the files round to their decimals, and bit for bit what a World
stepped by hand holds; a sweep spread over a Dask cluster of two worker processes (on
loopback) gives the same frame as a sweep here."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import shoal
from conftest import run

MILL = "species/scenes/default.toml"
VARY = {"neon_tetra.perception.range": [3.0, 5.0], "scene.world.size.0": [30.0, 40.0]}

# What the files' decimals can hide: half the last digit of `{:.4}` and `{:.6}`.
CSV_4 = 5e-5 + 1e-12
CSV_6 = 5e-7 + 1e-12


def assert_close_to_csv(frame: pd.DataFrame, csv: pd.DataFrame, atol: float):
    assert list(frame.columns) == list(csv.columns)
    assert len(frame) == len(csv)
    for name in frame.columns:
        ours, theirs = frame[name], csv[name]
        if isinstance(ours.dtype, pd.CategoricalDtype) or ours.dtype == object:
            assert list(ours.astype(str)) == list(theirs.astype(str)), name
        else:
            np.testing.assert_allclose(ours.to_numpy(np.float64), theirs.to_numpy(np.float64),
                                       rtol=0, atol=atol, err_msg=name)


def test_simulate_gives_the_cli_rows_at_full_precision(root: Path, shoal_bin: str, tmp_path: Path):
    run(shoal_bin, "simulate", MILL, "--steps", "120", "--every", "20", "--seed", "11",
        "--out", str(tmp_path), cwd=root)
    scene = shoal.load_scene(root / MILL)
    trajectories, metrics = shoal.simulate(scene, 120, every=20, seed=11)
    assert_close_to_csv(trajectories, pd.read_csv(tmp_path / "trajectories.csv"), CSV_4)
    assert_close_to_csv(metrics, pd.read_csv(tmp_path / "metrics.csv"), CSV_4)
    assert len(trajectories) > 100 and set(trajectories["step"]) == {20, 40, 60, 80, 100, 120}
    assert trajectories["x"].dtype == np.float32 and trajectories["time"].dtype == np.float64
    assert trajectories["step"].dtype == np.int64 and trajectories["fish"].dtype == np.int64
    assert isinstance(trajectories["species"].dtype, pd.CategoricalDtype)
    assert isinstance(trajectories["state"].dtype, pd.CategoricalDtype)
    assert metrics["neon_tetra_alive"].dtype == np.int64
    assert metrics["neon_tetra_polarisation"].dtype == np.float64
    # Not the files' text: the times are the world's own, not four decimals.
    assert (trajectories["time"] * 1e4 % 1 != 0).any()


def test_simulate_is_the_world_stepped_by_hand_bit_for_bit(root: Path):
    scene = shoal.load_scene(root / MILL)
    trajectories, metrics = shoal.simulate(scene, 60, every=20, seed=5)
    world = shoal.World(scene, seed=5)
    for step in (20, 40, 60):
        world.step(20)
        rows = trajectories[trajectories["step"] == step]
        fish = rows["fish"].to_numpy()
        assert (world.alive()[fish]).all()
        np.testing.assert_array_equal(rows[["x", "y", "z"]].to_numpy(), world.positions()[fish])
        np.testing.assert_array_equal(rows[["vx", "vy", "vz"]].to_numpy(), world.velocities()[fish])
        assert list(rows["state"].astype(str)) == [world.states()[f] for f in fish]
        assert rows["time"].iloc[0] == world.time
    measured = world.metrics()
    last = metrics.iloc[-1]
    for species, values in measured.items():
        assert last[f"{species}_polarisation"] == pytest.approx(values["polarisation"], rel=1e-6, nan_ok=True)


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
    assert_close_to_csv(here, expected, CSV_6)
    assert here["seed"].dtype == np.int64
    assert len(here) == 8 and list(here["run"]) == list(range(8))
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        assert all(addr.startswith("tcp://127.0.0.1:") for addr in client.scheduler_info()["workers"])
        spread = shoal.sweep(scene, VARY, replicates=2, steps=60, every=5, client=client)
        ran_on = client.run(lambda: __import__("os").getpid())
    assert len(ran_on) == 2, "two worker processes"
    pd.testing.assert_frame_equal(spread, here, check_exact=True)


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


def test_dask_runs_the_scene_that_was_loaded_not_the_files_on_disk(project: Path, tmp_path: Path, monkeypatch):
    distributed = pytest.importorskip("distributed")
    monkeypatch.chdir(project)
    scene = shoal.load_scene("species/scenes/default.toml")  # a relative path
    vary = {"neon_tetra.perception.range": [3.0, 5.0]}
    before = shoal.sweep(scene, vary, steps=40, every=5)
    # The file changes on disk after loading: nothing loaded changes with it.
    tetra = project / "species" / "neon_tetra.toml"
    tetra.write_text(tetra.read_text().replace("max_speed = 4.2", "max_speed = 2.0", 1))
    edited = shoal.sweep(shoal.load_scene("species/scenes/default.toml"), vary, steps=40, every=5)
    assert not edited.equals(before), "the edit matters to a scene loaded after it"
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # the workers start here, where the relative path is not
    here = shoal.sweep(scene, vary, steps=40, every=5)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        spread = shoal.sweep(scene, vary, steps=40, every=5, client=client)
    pd.testing.assert_frame_equal(here, before, check_exact=True)
    pd.testing.assert_frame_equal(spread, before, check_exact=True)
