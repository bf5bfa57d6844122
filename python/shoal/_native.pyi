"""Type stubs of Shoal's native module, so editors complete and check calls."""

from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

__version__: str
"""The workspace's version, the one the wheel and `shoal --version` carry."""

class Finding:
    """A located finding of the validator."""

    code: str
    severity: str
    file: str
    line: int
    column: int
    key: str
    message: str

class Scene:
    """A scene with its species, loaded and validated; edited by dotted keys."""

    @property
    def path(self) -> Path: ...
    @property
    def settings(self) -> list[tuple[str, float]]: ...
    @property
    def seed(self) -> int: ...
    @property
    def dt(self) -> float: ...
    @property
    def species(self) -> list[str]: ...
    def set(self, key: str, value: float) -> None: ...

class World:
    """A running world."""

    def __init__(self, scene: Scene, seed: int | None = None) -> None: ...
    def step(self, n: int = 1) -> None: ...
    @property
    def steps(self) -> int: ...
    @property
    def time(self) -> float: ...
    def __len__(self) -> int: ...
    def positions(self) -> npt.NDArray[np.float32]: ...
    def velocities(self) -> npt.NDArray[np.float32]: ...
    def species(self) -> npt.NDArray[np.int32]: ...
    def species_names(self) -> list[str]: ...
    def alive(self) -> npt.NDArray[np.bool_]: ...
    def states(self) -> list[str | None]: ...
    def motivation(self, name: str) -> npt.NDArray[np.float32]: ...
    def drawn(self, key: str) -> npt.NDArray[np.float64]: ...
    def metrics(self) -> dict[str, dict[str, float]]: ...

class SweepPlan:
    """A sweep prepared: the combinations configured and validated once."""

    def __init__(
        self,
        scene: Scene,
        vary: list[tuple[str, list[float]]],
        replicates: int = 1,
        steps: int = 3000,
        last: float = 0.5,
        every: int = 10,
    ) -> None: ...
    @property
    def header(self) -> list[str]: ...
    def runs(self) -> list[tuple[int, int, int]]: ...
    def values(self, combination: int) -> list[float]: ...
    def row(
        self, index: int, combination: int, replicate: int
    ) -> tuple[int, int, int, list[float]]: ...

def validate(paths: list[str]) -> list[Finding]: ...
def load_scene(path: str | PathLike[str]) -> Scene: ...
def _scene_from_carried(json: str, path: str | PathLike[str], settings: list[tuple[str, float]]) -> Scene: ...
def simulate_columns(
    scene: Scene, steps: int, every: int = 10, seed: int | None = None
) -> tuple[dict[str, Any], dict[str, Any]]: ...

class Tracks:
    """Tracked fish: positions per frame per fish in body lengths, NaN for a gap."""

    def __init__(
        self,
        positions: npt.NDArray[np.float64],
        frame_rate: float,
        body_length: float = 1.0,
        first_frame: int = 0,
    ) -> None: ...
    @staticmethod
    def read(
        path: str | PathLike[str],
        frame_rate: float | None = None,
        unit: str | None = None,
        body_length: float | None = None,
        species: str | None = None,
    ) -> Tracks: ...
    @property
    def frames(self) -> int: ...
    @property
    def fish(self) -> int: ...
    @property
    def frame_rate(self) -> float: ...
    @property
    def missing_share(self) -> float: ...
    def write_csv(self, path: str | PathLike[str]) -> None: ...
    def stats(
        self, start: float | None = None, end: float | None = None, three_d: bool = False
    ) -> dict[str, npt.NDArray[np.float64]]: ...

class FitPlan:
    """A fit of a scene's species to the statistics of tracks."""

    def __init__(
        self,
        scene: Scene,
        data: dict[str, npt.NDArray[np.float64]],
        vary: list[tuple[str, float, float]],
        frame_rate: float,
        species: str | None = None,
        grid: int = 5,
        seeds: int = 3,
        settle: int = 300,
        frames: int = 150,
        iterations: int = 25,
        starts: int = 3,
        three_d: bool = False,
    ) -> None: ...
    def grid_points(self) -> list[list[float]]: ...
    def distance(self, values: list[float]) -> float: ...
    def refine(self, grid: list[tuple[list[float], float]]) -> dict[str, object]: ...
