"""Reporters of your own, as Mesa's DataCollector has them: per-fish columns (a
motivation, a drawn value, the state's parent, a function of the World) in the
trajectories and per-world ones (a measure, a function) in the metrics, sampled every
`every` steps; and a sweep's runs as whole time series, as Mesa's batch_run gives them."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import shoal

DEFAULT = "species/scenes/default.toml"
GUPPIES = "species/scenes/guppies.toml"


def test_a_motivation_reporter_is_the_world_s_motivation_at_those_steps(root: Path):
    scene = shoal.load_scene(root / GUPPIES)
    reporters = {
        "fear": "motivation:fear",
        "parent": "parent",
        "far_x": lambda w: np.abs(w.positions()[:, 0]),
        "guppy_P": "metric:guppy.polarisation",
        "alive_count": lambda w: int(w.alive().sum()),
    }
    trajectories, metrics = shoal.simulate(scene, 60, every=20, seed=4, reporters=reporters)
    world = shoal.World(scene, seed=4)
    for step in (20, 40, 60):
        world.step(20)
        rows = trajectories[trajectories["step"] == step]
        fish = rows["fish"].to_numpy()
        np.testing.assert_array_equal(rows["fear"].to_numpy(), world.motivation("fear")[fish])
        np.testing.assert_array_equal(rows["far_x"].to_numpy(), np.abs(world.positions()[fish, 0]))
        # A state at the top has no parent: missing (NaN) in the frame, None from the World.
        assert rows["parent"].fillna("-").tolist() == [world.parents()[f] or "-" for f in fish]
        at = metrics[metrics["step"] == step].iloc[0]
        assert at["guppy_P"] == world.metrics()["guppy"]["polarisation"]
        assert at["alive_count"] == world.alive().sum()
    assert "calm" in set(trajectories["parent"].dropna()), "guppies in `shoal` are in `calm`"
    between = metrics[metrics["step"] % 20 != 0]
    assert between["guppy_P"].isna().all(), "a per-world reporter is NaN between samples"
    with pytest.raises(ValueError, match="reporter `nonsense`"):
        shoal.simulate(scene, 20, every=20, reporters={"x": "nonsense"})


def test_a_series_sweep_gives_each_run_s_time_series_whose_tail_is_the_average(root: Path):
    scene = shoal.load_scene(root / DEFAULT)
    vary = {"neon_tetra.perception.range": [3.0, 5.0]}
    series = shoal.sweep(scene, vary, replicates=2, steps=60, every=5, series=True)
    averages = shoal.sweep(scene, vary, replicates=2, steps=60, every=5)
    assert len(series) == 4 * 12 and list(series["run"].unique()) == [0, 1, 2, 3]
    assert set(series["step"]) == set(range(5, 61, 5))
    # The sweep's averages are the series' means over the last half of each run.
    tail = series[series["step"] > 30].groupby("run").mean(numeric_only=True)
    for column in ("neon_tetra_polarisation", "bull_shark_nn_distance"):
        np.testing.assert_allclose(tail[column].to_numpy(), averages[column].to_numpy(), rtol=1e-6)
    assert (series.groupby("run")["seed"].first().to_numpy() == averages["seed"].to_numpy()).all()
