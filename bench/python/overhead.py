"""What stepping from Python costs over stepping in Rust, at 10,000 fish.

The same scene, seed and steps: `World.step` from the `shoal` package against the
`step-time` bench binary, both timed around the stepping only, best of three runs each.

    cargo build --release -p shoal-bench --bin step-time
    python bench/python/overhead.py [--fish 10000] [--steps 200]
"""

import argparse
import re
import subprocess
import tempfile
import time
from pathlib import Path

import shoal

ROOT = Path(__file__).resolve().parents[2]


def crowd_scene(folder: Path, fish: int) -> Path:
    """The mill scene with `fish` fish, written beside a copy of its species."""
    (folder / "scenes").mkdir(parents=True)
    (folder / "shoal.toml").write_text("# project root marker\n")
    for species in (ROOT / "species/schooling").glob("*.toml"):
        (folder / species.name).write_text(species.read_text())
    text = (ROOT / "species/schooling/scenes/mill.toml").read_text()
    scene = folder / "scenes/crowd.toml"
    # As dense as the shipped hundred: the start ball grows with the cube root.
    radius = 6.0 * (fish / 100) ** (1 / 3)
    text = re.sub(r"count = \d+", f"count = {fish}", text, count=1)
    scene.write_text(text.replace("radius = 6.0", f"radius = {radius:.1f}", 1))
    return scene


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--fish", type=int, default=10_000)
    parser.add_argument("--steps", type=int, default=100)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        scene = crowd_scene(Path(tmp), args.fish)
        rust = []
        for _ in range(3):
            out = subprocess.run(
                [str(ROOT / "target/release/step-time"), str(scene), "--steps", str(args.steps)],
                check=True, capture_output=True, text=True,
            ).stdout
            rust.append(float(out.split()[1]))
        python = []
        loaded = shoal.load_scene(scene)
        for _ in range(3):
            world = shoal.World(loaded, seed=1)
            start = time.perf_counter()
            world.step(args.steps)
            python.append(time.perf_counter() - start)
    r, p = min(rust), min(python)
    print(f"{args.fish} fish, {args.steps} steps: Rust {r:.3f} s, Python {p:.3f} s, Python/Rust {p / r:.3f}")


if __name__ == "__main__":
    main()
