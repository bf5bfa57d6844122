"""Where nothing is defined, nothing is made up: an eaten fish has no position, velocity,
state or motivation (NaN, None), and a measure of fewer than two fish (the order, the
nearest neighbour of a lone barracuda) is NaN, in Python and in the command line's
`metrics.csv` alike."""

from pathlib import Path

import numpy as np
import pandas as pd

import shoal
from conftest import run

DEFAULT = "species/scenes/default.toml"
GUPPIES = "species/scenes/guppies.toml"


def test_eaten_fish_are_nan_and_have_no_state(root: Path):
    world = shoal.World(shoal.load_scene(root / DEFAULT))
    for _ in range(40):
        world.step(100)
        if not world.alive().all():
            break
    dead = ~world.alive()
    assert dead.any(), "a shark or dolphin caught a fish"
    assert np.isnan(world.positions()[dead]).all()
    assert np.isnan(world.velocities()[dead]).all()
    assert np.isnan(world.motivation("fear")[dead]).all()
    states = world.states()
    assert all(states[i] is None for i in np.flatnonzero(dead))
    assert not np.isnan(world.positions()[~dead]).any()
    assert all(states[i] is not None for i in np.flatnonzero(~dead))


def test_a_lone_fish_has_no_order_nor_nearest_neighbour(root: Path, shoal_bin: str, tmp_path: Path):
    scene = shoal.load_scene(root / GUPPIES)
    world = shoal.World(scene)
    world.step(5)
    barracuda = world.metrics()["barracuda"]
    assert barracuda["alive"] == 1
    for measure in ("polarisation", "rotation", "nn_distance"):
        assert np.isnan(barracuda[measure]), measure
    assert not np.isnan(world.metrics()["guppy"]["polarisation"])
    _, metrics = shoal.simulate(scene, 5)
    assert metrics["barracuda_polarisation"].isna().all()
    run(shoal_bin, "simulate", GUPPIES, "--steps", "5", "--out", str(tmp_path), cwd=root)
    cli = pd.read_csv(tmp_path / "metrics.csv")
    assert cli["barracuda_nn_distance"].isna().all(), "the CLI writes NaN too"
    assert cli["guppy_nn_distance"].notna().all()
