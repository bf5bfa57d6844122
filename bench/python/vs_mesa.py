"""Steps per second of Shoal and of Mesa's boid flockers at equal fish count and
neighbourhood radius.

Mesa (`pip install mesa networkx`): its example `BoidFlockers`, vision 10, in a square
sized so there is one boid per 100 square units as in its default. Shoal: the zone-model
fish of `species/schooling/mill.toml` with a perception range of 10 and its zones inside
it (r_r 1, Δr_o 1, Δr_a 8), started in a ball sized so that a fish has as many mates
within 10 units as a boid has (about three). Each is stepped for at least a second
(fewer steps where one step takes longer), and the rate printed.

    python bench/python/vs_mesa.py [--fish 100 1000 10000]
"""

import argparse
import math
import re
import tempfile
import time
from pathlib import Path

import shoal

ROOT = Path(__file__).resolve().parents[2]


def rate(step, budget: float = 1.0, most: int = 1000) -> float:
    """Steps per second of `step()`, over at least `budget` seconds or `most` steps."""
    step()  # warm up
    n, start = 0, time.perf_counter()
    while n < most and time.perf_counter() - start < budget:
        step()
        n += 1
    return n / (time.perf_counter() - start)


def mesa_rate(fish: int) -> float:
    from mesa.examples.basic.boid_flockers.model import BoidFlockers

    side = 10 * math.sqrt(fish)
    model = BoidFlockers(population_size=fish, width=side, height=side, vision=10, seed=1)
    return rate(model.step)


def shoal_rate(fish: int, folder: Path) -> float:
    (folder / "scenes").mkdir(parents=True, exist_ok=True)
    (folder / "shoal.toml").write_text("# project root marker\n")
    for species in (ROOT / "species/schooling").glob("*.toml"):
        (folder / species.name).write_text(species.read_text())
    radius = (fish / (3.14 / (4 / 3 * math.pi * 1000)) / (4 / 3 * math.pi)) ** (1 / 3)
    text = (ROOT / "species/schooling/scenes/mill.toml").read_text()
    text = re.sub(r"count = \d+", f"count = {fish}", text, count=1)
    text = text.replace("radius = 6.0", f"radius = {radius:.1f}", 1)
    path = folder / f"scenes/flock{fish}.toml"
    path.write_text(text)
    scene = shoal.load_scene(path)
    scene.set("couzin_mill.perception.range", 10.0)
    scene.set("couzin_mill.behaviours.school.attraction", 8.0)
    world = shoal.World(scene, seed=1)
    return rate(lambda: world.step(1))


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--fish", type=int, nargs="+", default=[100, 1000, 10000])
    args = parser.parse_args()
    print("| fish | Shoal steps/s | Mesa steps/s | Shoal / Mesa |")
    print("|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for fish in args.fish:
            s, m = shoal_rate(fish, Path(tmp)), mesa_rate(fish)
            print(f"| {fish:,} | {s:,.1f} | {m:,.2f} | {s / m:,.0f}x |", flush=True)


if __name__ == "__main__":
    main()
