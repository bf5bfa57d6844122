"""A notebook's habits: an interrupt stops a long step at a step boundary, threads that
share one World take turns (every step runs, no internal error), and every value a
scene file refuses is refused from Python too, with the file's message."""

import math
import os
import signal
import threading
import time
from pathlib import Path

import pytest

import shoal

MILL = "species/scenes/default.toml"


@pytest.fixture
def interruptible():
    """Ctrl-C raises KeyboardInterrupt, as in a notebook, however pytest was started: a
    process started in the background of a non-interactive shell ignores SIGINT, and
    Python then installs no handler of its own."""
    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, before)


def test_an_interrupt_stops_a_long_step_within_two_seconds(root: Path, interruptible):
    world = shoal.World(shoal.load_scene(root / MILL))
    # A step count that would take a minute, so that an interrupt that never lands
    # fails the test instead of hanging it.
    timed = time.monotonic()
    world.step(20)
    per_step = max((time.monotonic() - timed) / 20, 1e-6)
    long = int(60 / per_step)
    before = world.steps
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    started = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        world.step(long)
    stopped = time.monotonic() - started
    assert stopped < 2.5, f"the interrupt took {stopped:.2f} s"
    steps = world.steps
    assert before < steps < before + long
    world.step(1)
    assert world.steps == steps + 1, "the world was left at a step boundary, and steps on"


def test_four_threads_stepping_one_world_take_turns(root: Path):
    world = shoal.World(shoal.load_scene(root / MILL))
    errors: list[BaseException] = []

    def run():
        try:
            for _ in range(25):
                world.step(2)
                world.positions()
        except BaseException as e:  # noqa: BLE001 - any failure is the test's
            errors.append(e)

    threads = [threading.Thread(target=run) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert world.steps == 4 * 25 * 2, "every step of every thread ran"


def test_values_the_file_refuses_are_value_errors_with_its_messages(root: Path):
    scene = shoal.load_scene(root / MILL)
    for dt in (0.0, -0.1):
        with pytest.raises(ValueError, match="dt"):
            scene.set("scene.dt", dt)
    with pytest.raises(ValueError, match="must be a finite number, not NaN"):
        scene.set("neon_tetra.body.mass", math.nan)
    with pytest.raises(ValueError) as negative:
        scene.set("scene.population.0.count", -2)
    assert "unsupported" not in str(negative.value)
    assert scene.dt == pytest.approx(1 / 60), "a refused value changes nothing"
    with pytest.raises(ValueError, match="a seed is a whole number"):
        shoal.World(scene, seed=-1)
    with pytest.raises(ValueError, match="a step count is 0 or more"):
        shoal.step(shoal.World(scene), -1)
