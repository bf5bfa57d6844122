"""The installed distribution is `shoal-fish` at the workspace's one version (the root
`Cargo.toml`), imported as `shoal`, and carries both licence files and its readme."""

import importlib.metadata
import re
import tomllib

import shoal


def test_the_distribution_is_shoal_fish_at_the_workspace_version(root):
    with open(root / "Cargo.toml", "rb") as f:
        version = tomllib.load(f)["workspace"]["package"]["version"]
    assert shoal.__version__ == version
    assert importlib.metadata.version("shoal-fish") == version


def test_the_wheel_carries_both_licences_and_the_project_s_links(root):
    dist = importlib.metadata.distribution("shoal-fish")
    files = {p.name for p in dist.files or []}
    assert {"LICENSE-MIT", "LICENSE-APACHE"} <= files, f"licences missing from {sorted(files)}"
    meta = dist.metadata
    assert meta["License-Expression"] == "MIT OR Apache-2.0"
    with open(root / "Cargo.toml", "rb") as f:
        repository = tomllib.load(f)["workspace"]["package"]["repository"]
    urls = meta.get_all("Project-URL") or []
    assert any(u.endswith(repository) for u in urls), f"no project URL {repository} in {urls}"
    text = dist.read_text("METADATA") or ""
    assert re.search(r"^# shoal-fish", text, re.M), "the readme is the long description"
