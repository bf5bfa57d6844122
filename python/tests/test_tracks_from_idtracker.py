"""Tracked fish from idtracker.ai's ``trajectories.npy`` go through the same Rust code as
the command line's files: their statistics in pandas, gaps kept, and a CSV the command
line reads back to the same numbers."""

import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

import shoal


def idtracker_file(path: Path, frames: int = 200, fish: int = 8) -> Path:
    """A pickled dictionary as idtracker.ai writes it: fish on a circle of 150 px at
    20 px per frame, body length 30 px, 25 frames per second, some detections lost."""
    t = np.arange(frames)[:, None]
    phase = 2 * math.pi * np.arange(fish)[None, :] / fish
    angle = phase + t * (20.0 / 150.0)
    xy = np.stack([500 + 150 * np.cos(angle), 400 + 150 * np.sin(angle)], axis=-1)
    xy[5, 2] = np.nan  # a fish lost for a frame
    xy[50:60, 3] = np.nan
    np.save(path, {"trajectories": xy, "frames_per_second": 25.0, "body_length": 30.0, "version": "5.2"}, allow_pickle=True)
    return path


def test_idtracker_tracks_have_the_circles_statistics(tmp_path: Path) -> None:
    tracks = shoal.read_idtracker(str(idtracker_file(tmp_path / "trajectories.npy")))
    assert (tracks.frames, tracks.fish) == (200, 8)
    assert tracks.missing_share == pytest.approx(11 / 1600)
    stats = shoal.track_stats(tracks)
    summary = stats["summary"]
    # 20 px per frame at 25 fps over a 30 px body: 16.7 BL/s, turning 25 * 20/150 rad/s.
    assert summary.loc["speed", "50%"] == pytest.approx(20 * 25 / 30, rel=1e-2)
    assert summary.loc["turning_rate", "50%"] == pytest.approx(25 * 20 / 150, rel=1e-2)
    assert summary.loc["centroid_distance", "50%"] == pytest.approx(150 / 30, rel=1e-2)
    assert stats["order"]["rotation"].min() > 0.99
    assert not stats["samples"]["value"].isna().any(), "gaps leave values out, never NaN"


def test_idtracker_tracks_written_as_csv_read_back_the_same_on_the_command_line(
    tmp_path: Path, shoal_bin: str
) -> None:
    tracks = shoal.read_idtracker(str(idtracker_file(tmp_path / "trajectories.npy")))
    csv = tmp_path / "school.csv"
    tracks.write_csv(str(csv))
    assert (tmp_path / "school.toml").read_text().count("unit = \"bl\"") == 1
    again = shoal.Tracks.read(str(csv))
    assert (again.frames, again.fish) == (tracks.frames, tracks.fish)
    ours = shoal.track_stats(tracks)["summary"]
    theirs = shoal.track_stats(again)["summary"]
    assert np.allclose(ours.to_numpy(), theirs.to_numpy(), rtol=1e-9)
    out = subprocess.run(
        [shoal_bin, "tracks", "stats", str(csv)], capture_output=True, text=True, check=True
    )
    assert "turning_rate" in out.stdout and "8 fish, 200 frames" in out.stderr


def test_a_file_that_is_not_idtracker_output_is_a_clear_error(tmp_path: Path) -> None:
    path = tmp_path / "plain.npy"
    np.save(path, np.zeros((3, 2)))
    with pytest.raises(ValueError, match="not idtracker.ai's trajectories"):
        shoal.read_idtracker(str(path))
    with pytest.raises(ValueError, match="last axis holds x, y"):
        shoal.Tracks(np.zeros((4, 2, 5)), 25.0)
