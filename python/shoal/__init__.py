"""Shoal from Python: fish behaviour as data.

Validate species files, load a scene and change its keys by the dotted names
``shoal sweep`` uses, step a world and read it as NumPy arrays, run ``simulate`` and
``sweep`` into pandas DataFrames with the same columns and values as the command line's
CSV files, spread a sweep over a Dask cluster you already have, and read tracked fish
(idtracker.ai's ``trajectories.npy``, TRex, CSV) into the statistics ``shoal tracks``
computes.
"""

from __future__ import annotations

import math
import pickle
from typing import Any, Callable, Iterable, Mapping, Sequence

import numpy as np
import pandas as pd

from shoal._native import FitPlan, Finding, Scene, Tracks, World, SweepPlan, load_scene, simulate_columns
from shoal._native import validate as _validate
from shoal._native import __version__

__all__ = [
    "__version__",
    "Finding",
    "Scene",
    "Tracks",
    "fit",
    "World",
    "load_scene",
    "read_idtracker",
    "track_stats",
    "simulate",
    "sweep",
    "validate",
]


def validate(paths: str | Sequence[str]) -> list[Finding]:
    """Every finding in the species and scene files at ``paths`` (files or folders).

    The same findings ``shoal validate`` prints, each with its ``code``, ``severity``,
    ``file``, ``line``, ``column``, ``key`` and ``message``.
    """
    if isinstance(paths, (str, bytes)) or hasattr(paths, "__fspath__"):
        paths = [paths]
    return _validate([str(p) for p in paths])


def _progress(total: int, desc: str):
    """A tqdm bar (the notebook one where a notebook runs), or ``None`` without tqdm."""
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    return tqdm(total=total, desc=desc, leave=False)


def step(world: World, n: int, chunk: int = 100) -> World:
    """Steps ``world`` ``n`` times with a progress bar where tqdm is installed.

    ``n`` and ``chunk`` are refused as ``World.step`` refuses a count: below 0 (and a
    chunk below 1) is a ``ValueError``.
    """
    if n < 0:
        raise ValueError(f"a step count is 0 or more, not {n}")
    if chunk < 1:
        raise ValueError(f"a chunk is 1 step or more, not {chunk}")
    bar = _progress(n, "stepping") if n >= 10 * chunk else None
    done = 0
    while done < n:
        k = min(chunk, n - done)
        world.step(k)
        done += k
        if bar is not None:
            bar.update(k)
    if bar is not None:
        bar.close()
    return world


def _fish_report(world: World, reporter) -> Any:
    """A reporter's value: a per-fish array (length ``len(world)``) or one number."""
    if callable(reporter):
        return reporter(world)
    kind, _, name = reporter.partition(":")
    if kind == "motivation":
        return world.motivation(name)
    if kind == "drawn":
        return world.drawn(name)
    if kind == "parent":
        return np.array(world.parents(), dtype=object)
    if kind == "metric":
        species, _, measure = name.partition(".")
        return world.metrics()[species][measure]
    raise ValueError(
        f"reporter `{reporter}`: write motivation:NAME, drawn:KEY, parent, "
        "metric:SPECIES.MEASURE, or pass a function of the World"
    )


def simulate(
    scene: Scene,
    steps: int,
    every: int = 10,
    seed: int | None = None,
    reporters: Mapping[str, Any] | None = None,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Runs ``scene`` for ``steps`` steps and returns ``(trajectories, metrics)``.

    The DataFrames have the columns of ``shoal simulate --out``'s ``trajectories.csv``
    (a row per living fish every ``every`` steps) and ``metrics.csv`` (a row per step),
    built from the runtime's own values rather than the files' four decimals: positions
    and velocities float32, times and measures float64, counts int64, ``species`` and
    ``state`` categories. A measure with nothing to measure (the order or nearest
    neighbour of fewer than two fish, a host-moved body's) is NaN.

    ``reporters`` adds columns of your own, sampled every ``every`` steps, as Mesa's
    ``DataCollector`` does: ``{"fear": "motivation:fear", "speed": "drawn:body.cruise_speed",
    "parent": "parent", "P": "metric:neon_tetra.polarisation", "mean_x": lambda w: ...}``.
    A reporter that gives one value per fish (``motivation:``, ``drawn:``, ``parent``, or a
    function returning an array of ``len(world)``) becomes a column of ``trajectories``;
    one that gives a single number (``metric:SPECIES.MEASURE``, or a function returning a
    number) becomes a column of ``metrics``, NaN on the steps between samples.
    """
    trajectories, metrics = simulate_columns(scene, steps, every, seed)
    frame, measures = pd.DataFrame(trajectories), pd.DataFrame(metrics)
    for name in ("species", "state"):
        frame[name] = frame[name].astype("category")
    if reporters:
        _report(scene, steps, every, seed, reporters, frame, measures)
    return frame, measures


def _report(scene, steps, every, seed, reporters, frame, measures) -> None:
    """Fills the reporters' columns from a World stepped alongside (the same run, bit for
    bit: a World and ``simulate`` step alike)."""
    world = World(scene, seed=seed)
    per_fish = {name: [] for name in reporters}
    per_world = {name: np.full(len(measures), np.nan) for name in reporters}
    kinds: dict[str, str] = {}
    for step in range(every, steps + 1, every):
        world.step(every)
        alive = world.alive()
        for name, reporter in reporters.items():
            value = _fish_report(world, reporter)
            fish_values = isinstance(value, np.ndarray) and value.shape[:1] == (len(world),)
            kind = "fish" if fish_values else "world"
            if kinds.setdefault(name, kind) != kind:
                raise ValueError(f"reporter `{name}` gave per-fish values at one step and not at another")
            if fish_values:
                per_fish[name].append(value[alive])
            else:
                per_world[name][step - 1] = float(value)
    for name, kind in kinds.items():
        if kind == "fish":
            frame[name] = np.concatenate(per_fish[name]) if per_fish[name] else []
        else:
            measures[name] = per_world[name]


def _run_task(scene: Scene, values: list, options: dict, run: tuple) -> tuple:
    """One sweep run on a worker: the scene the caller loaded (pickled with its texts and
    settings), only the run's own combination configured (`values`: its keys each with
    its one value), one row back."""
    index, _, replicate = run
    return SweepPlan(scene, values, **options).row(index, 0, replicate)


def sweep(
    scene: Scene,
    vary: Mapping[str, Iterable[float]],
    replicates: int = 1,
    steps: int = 3000,
    last: float = 0.5,
    every: int = 10,
    client: Any = None,
    series: bool = False,
) -> pd.DataFrame:
    """Runs every combination of the ``vary`` keys' values ``replicates`` times.

    With ``series=True`` it returns each run's whole time series instead of its averages,
    as Mesa's ``batch_run`` does: a long frame of run, replicate, seed, the keys' values,
    step and time, and every species' group measures every ``every`` steps.

    Returns the rows ``shoal sweep`` writes to ``sweep.csv``: run, replicate, seed, the
    varied keys' values, and each species' group measures averaged over the last
    ``last`` share of each run, at full precision (the file rounds to six decimals; a
    measure with nothing to measure is NaN). Keys are named as ``shoal sweep --vary`` names them; the
    first key varies slowest.

    With a ``dask.distributed.Client``, each run is a task on its workers and the rows
    are gathered in run order; without one, the runs go one after the other here.
    """
    vary_list = [(key, [float(v) for v in values]) for key, values in vary.items()]
    options = dict(replicates=replicates, steps=steps, last=last, every=every)
    plan = SweepPlan(scene, vary_list, **options)
    runs = plan.runs()
    if series:
        return _series(scene, vary_list, plan, runs, steps, every, client)
    if client is None:
        bar = _progress(len(runs), "sweeping")
        rows = []
        for run in runs:
            rows.append(plan.row(*run))
            if bar is not None:
                bar.update(1)
        if bar is not None:
            bar.close()
    else:
        def own(combination: int) -> list:
            return [(key, [v]) for (key, _), v in zip(vary_list, plan.values(combination))]

        # The scene itself goes to the workers (its texts, not its path), once.
        carried = client.scatter(scene, broadcast=True)
        futures = [
            client.submit(_run_task, carried, own(run[1]), options, run, pure=False)
            for run in runs
        ]
        rows = client.gather(futures)
    # Full precision: the run, replicate and seed as int64, every value float64.
    flat = [[index, replicate, seed, *values] for index, replicate, seed, values in rows]
    frame = pd.DataFrame(flat, columns=plan.header)
    for name in ("run", "replicate", "seed"):
        frame[name] = frame[name].astype("int64")
    return frame


def _series_task(scene: Scene, settings: list, seed: int, steps: int, every: int) -> list:
    """One run's time series: the scene (a copy, carried whole) with the run's own
    settings, stepped from `seed`, its group measures every `every` steps."""
    scene = pickle.loads(pickle.dumps(scene))  # the run's own copy to set keys on
    for key, value in settings:
        scene.set(key, value)
    world = World(scene, seed=seed)
    rows = []
    for _ in range(every, steps + 1, every):
        world.step(every)
        measures = world.metrics()
        rows.append([world.steps, world.time, *(v for m in measures.values() for v in m.values())])
    return rows


def _series(scene, vary_list, plan, runs, steps, every, client) -> pd.DataFrame:
    """``sweep(series=True)``: every run's time series, in run order."""
    keys = [key for key, _ in vary_list]
    tasks = []
    for index, combination, replicate in runs:
        values = plan.values(combination)
        seed = scene.seed + replicate
        tasks.append(((index, replicate, seed, values), list(zip(keys, values)), seed))
    if client is None:
        results = [_series_task(scene, settings, seed, steps, every) for _, settings, seed in tasks]
    else:
        carried = client.scatter(scene, broadcast=True)
        results = client.gather([
            client.submit(_series_task, carried, settings, seed, steps, every, pure=False)
            for _, settings, seed in tasks
        ])
    names = World(scene).metrics()
    measures = [f"{s}_{m}" for s, ms in names.items() for m in ms]
    flat = [[index, replicate, seed, *values, *row]
            for ((index, replicate, seed, values), _, _), rows in zip(tasks, results) for row in rows]
    frame = pd.DataFrame(flat, columns=["run", "replicate", "seed", *keys, "step", "time", *measures])
    for name in ("run", "replicate", "seed", "step"):
        frame[name] = frame[name].astype("int64")
    return frame


def read_idtracker(
    path: str, frame_rate: float | None = None, body_length: float | None = None
) -> Tracks:
    """The tracks in idtracker.ai's ``trajectories.npy`` (a pickled dictionary).

    Its ``trajectories`` are ``(frames, fish, 2)`` pixels with NaN where a fish was not
    found, kept as gaps; ``frames_per_second`` and ``body_length`` (pixels) come from the
    file unless given. Write the result with ``Tracks.write_csv`` to use it with
    ``shoal tracks`` and ``shoal fit``.
    """
    import numpy as np

    data = np.load(path, allow_pickle=True)
    if data.shape != () or not isinstance(data.item(), dict):
        raise ValueError(f"{path}: not idtracker.ai's trajectories (a pickled dictionary)")
    found = data.item()
    if "trajectories" not in found:
        raise ValueError(f"{path}: no `trajectories` in the file (its keys: {', '.join(map(str, found))})")
    positions = np.asarray(found["trajectories"], dtype=np.float64)
    if positions.ndim != 3:
        raise ValueError(f"{path}: `trajectories` has shape {positions.shape}, not (frames, fish, 2)")
    rate = frame_rate if frame_rate is not None else found.get("frames_per_second")
    length = body_length if body_length is not None else found.get("body_length")
    if rate is None:
        raise ValueError(f"{path}: no `frames_per_second` in the file: give frame_rate=")
    if length is None:
        raise ValueError(f"{path}: no `body_length` in the file: give body_length= (pixels)")
    return Tracks(positions, float(rate), float(length))


def track_stats(
    tracks: Tracks, start: float | None = None, end: float | None = None, three_d: bool = False
) -> dict[str, pd.DataFrame]:
    """The statistics of ``tracks`` as DataFrames, as ``shoal tracks stats`` writes them.

    ``samples``: one row per value (``statistic``, ``value``), in body lengths and
    seconds; ``order``: polarisation and rotation over time; ``summary``: each
    statistic's count, mean and quartiles.
    """
    raw = tracks.stats(start=start, end=end, three_d=three_d)
    order = pd.DataFrame(
        {"time": raw["time"], "polarisation": raw["polarisation"], "rotation": raw["rotation"]}
    )
    names = [k for k in raw if k != "time"]
    samples = pd.concat(
        [pd.DataFrame({"statistic": name, "value": raw[name]}) for name in names],
        ignore_index=True,
    )
    summary = samples.groupby("statistic", sort=False)["value"].describe()[
        ["count", "mean", "25%", "50%", "75%"]
    ]
    return {"samples": samples, "order": order, "summary": summary}


def _fit_task(scene: Scene, data: dict, vary: list, options: dict, point: list) -> float:
    """One grid point of a fit on a worker: the scene the caller loaded (pickled with its
    texts and settings), the plan made again from plain arguments, one distance back."""
    return FitPlan(scene, data, vary, **options).distance(point)


def fit(
    scene: Scene,
    tracks: Tracks | Sequence[Tracks],
    vary: Mapping[str, tuple[float, float]],
    *,
    species: str | None = None,
    grid: int = 5,
    seeds: int = 3,
    settle: int = 300,
    frames: int | None = None,
    start: float | None = None,
    end: float | None = None,
    three_d: bool = False,
    iterations: int = 25,
    starts: int = 3,
    client: Any = None,
) -> dict[str, Any]:
    """Fits ``vary`` (``{key: (low, high)}``) of a species of ``scene`` to tracked fish, as
    ``shoal fit`` does.

    ``tracks`` are trials of one experiment (pooled), their statistics taken from
    ``start`` to ``end`` seconds. The grid's points are measured in parallel here, or
    each as a task on ``client`` (a ``dask.distributed.Client``) where one is given; the
    local stage (Nelder–Mead from the best ``starts`` grid points) runs here. Returns the
    best ``values`` (by key), their ``distance`` and every candidate in ``trials`` (a
    DataFrame: ``stage``, the keys, ``distance``).
    """
    import numpy as np

    if isinstance(tracks, Tracks):
        tracks = [tracks]
    if not tracks:
        raise ValueError("fit: no tracks given")
    stats = [t.stats(start=start, end=end, three_d=three_d) for t in tracks]
    data = {name: np.concatenate([s[name] for s in stats]) for name in stats[0]}
    rate = tracks[0].frame_rate
    if frames is None:
        first = math.ceil((start or 0.0) * rate)
        last = tracks[0].frames if end is None else min(tracks[0].frames, math.floor(end * rate) + 1)
        frames = max(last - first, 3)
    keys = list(vary)
    bounds = [(key, float(vary[key][0]), float(vary[key][1])) for key in keys]
    options = dict(
        frame_rate=rate, species=species, grid=grid, seeds=seeds, settle=settle,
        frames=frames, iterations=iterations, starts=starts, three_d=three_d,
    )
    plan = FitPlan(scene, data, bounds, **options)
    points = plan.grid_points()
    if client is None:
        bar = _progress(len(points), "fit grid")
        distances = []
        for point in points:
            distances.append(plan.distance(point))
            if bar is not None:
                bar.update(1)
        if bar is not None:
            bar.close()
    else:
        shared = client.scatter(data, broadcast=True)
        carried = client.scatter(scene, broadcast=True)
        futures = [
            client.submit(_fit_task, carried, shared, bounds, options, p, pure=False)
            for p in points
        ]
        distances = client.gather(futures)
    result = plan.refine(list(zip(points, distances)))
    trials = pd.DataFrame(
        [[stage, *values, distance] for stage, values, distance in result["trials"]],
        columns=["stage", *keys, "distance"],
    )
    return {"values": dict(zip(keys, result["values"])), "distance": result["distance"], "trials": trials}
