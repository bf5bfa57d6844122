"""A world reads as NumPy arrays of the documented shapes and dtypes, filled in Rust
(no Python object per fish), and steps with the GIL released."""

import threading
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

import shoal

MILL = "species/scenes/default.toml"


def test_arrays_have_their_shapes_and_dtypes(root: Path):
    world = shoal.World(shoal.load_scene(root / MILL), seed=3)
    world.step(10)
    n = len(world)
    assert world.positions().shape == (n, 3) and world.positions().dtype == np.float32
    assert world.velocities().shape == (n, 3) and world.velocities().dtype == np.float32
    assert world.species().shape == (n,) and world.species().dtype == np.int32
    assert world.alive().dtype == np.bool_
    assert len(world.states()) == n
    names = world.species_names()
    assert names == ["neon_tetra", "bull_shark", "dolphin"]
    fear = world.motivation("fear")
    assert fear.shape == (n,) and fear.dtype == np.float32
    # Every species of the default scene has fear; hunger only the hunters.
    hunger = world.motivation("hunger")
    tetras = world.species() == names.index("neon_tetra")
    assert np.isnan(hunger[tetras]).all() and not np.isnan(hunger[~tetras]).any()
    assert world.steps == 10 and world.time == pytest.approx(10 * world_dt(root))
    metrics = world.metrics()
    assert list(metrics) == names and metrics["neon_tetra"]["alive"] > 0


def world_dt(root: Path) -> float:
    return shoal.load_scene(root / MILL).dt


def test_the_same_seed_gives_the_same_world(root: Path):
    scene = shoal.load_scene(root / MILL)
    a, b = shoal.World(scene, seed=5), shoal.World(scene, seed=5)
    a.step(50)
    b.step(50)
    assert np.array_equal(a.positions(), b.positions())


def test_step_lets_other_python_threads_run(root: Path):
    world = shoal.World(shoal.load_scene(root / MILL), seed=1)
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    thread = threading.Thread(target=count)
    thread.start()
    time.sleep(0.05)
    start = time.perf_counter()
    world.step(3000)
    end = time.perf_counter()
    stop.set()
    thread.join()
    during = [t for t in ticks if start < t < end]
    assert end - start > 0.2, "the step was long enough to tell"
    assert len(during) > 20, f"the other thread ran {len(during)} times in {end - start:.2f} s of stepping"


def test_a_hundred_thousand_fish_are_read_without_a_python_object_each(project: Path):
    scene_path = project / "species/scenes/crowd.toml"
    text = (project / MILL).read_text()
    scene_path.write_text(text.replace("count = 120", "count = 100000", 1))
    world = shoal.World(shoal.load_scene(scene_path), seed=2)
    assert len(world) > 100_000
    tracemalloc.start()
    positions = world.positions()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert positions.shape == (len(world), 3)
    # 100,000 Python floats would take megabytes; the array's buffer is Rust's.
    assert peak < 200_000, f"{peak} bytes allocated through Python"
    assert positions.flags["C_CONTIGUOUS"]
