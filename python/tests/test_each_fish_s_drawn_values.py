"""Each fish's own values of the keys its species draws from distributions, read from
Python, are the ones the command line writes to `drawn.csv` for the same run."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import shoal
from conftest import run

SORTING = "species/schooling/scenes/spatial_sorting.toml"


def test_drawn_values_are_the_cli_s_drawn_csv(root: Path, shoal_bin: str, tmp_path: Path):
    run(shoal_bin, "simulate", SORTING, "--steps", "1", "--out", str(tmp_path), cwd=root)
    drawn = pd.read_csv(tmp_path / "drawn.csv")
    world = shoal.World(shoal.load_scene(root / SORTING))
    for key in ["body.cruise_speed", "body.radius"]:
        expected = drawn[drawn["key"] == key].set_index("fish")["value"].sort_index()
        values = world.drawn(key)
        assert values.dtype == np.float64 and len(values) == len(world)
        assert len(expected) == len(world)
        np.testing.assert_allclose(values, expected.to_numpy(), rtol=1e-12)
    speeds = world.drawn("body.cruise_speed")
    assert speeds.std() > 0.2, "the fish differ"


def test_a_key_no_species_draws_is_a_value_error(root: Path):
    world = shoal.World(shoal.load_scene(root / SORTING))
    with pytest.raises(ValueError, match="draws `body.mass`"):
        world.drawn("body.mass")
