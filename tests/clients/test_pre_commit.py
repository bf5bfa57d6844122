"""The `shoal-validate` hook as pre-commit itself runs it (`pre-commit try-repo`), in a
scratch repository holding one valid and one broken species: the hook fails on the
broken file with its located message, and passes once it is fixed. What it installed is
the default build, without the renderer: its `shoal edit` names the feature instead."""

import os
import pathlib
import subprocess

from conftest import ROOT

VALID = '''name = "glass_catfish"
tags = ["prey"]
body = { radius = 0.1, mass = 1.0, max_force = 2.0, max_speed = 2.0, cruise_speed = 1.0, min_speed = 0.3 }
perception = { range = 3.0, fov = 270, sees = ["predator"] }
initial_state = "calm"

[motivations.fear]
model = "proximity"
comfort_zone = 1.0
fears = ["predator"]

[behaviours.cruise]
kind = "wander"

[behaviours.escape]
kind = "flee"
from = ["predator"]

[states.calm]
behaviours = { cruise = 1.0 }

[states.fleeing]
behaviours = { escape = 2.0, cruise = 0.2 }

[[transitions]]
from = "calm"
to = "fleeing"
when = "fear > 0.5"

[[transitions]]
from = "fleeing"
to = "calm"
when = "fear < 0.1 and time_in_state > 2"
'''


def git(repo: pathlib.Path, *args: str) -> None:
    subprocess.run(["git", *args], cwd=repo, check=True, capture_output=True)


def try_repo(repo: pathlib.Path, env: dict) -> subprocess.CompletedProcess:
    return subprocess.run(
        ["pre-commit", "try-repo", str(ROOT), "shoal-validate", "--all-files"],
        cwd=repo,
        env=env,
        capture_output=True,
        text=True,
        timeout=3600,
    )


def test_the_hook_fails_on_a_broken_species_with_its_location_and_passes_when_fixed(tmp_path):
    repo = tmp_path / "aquarium"
    (repo / "species").mkdir(parents=True)
    (repo / "species" / "glass_catfish.toml").write_text(VALID)
    broken = VALID.replace("glass_catfish", "ghost_catfish").replace("cruise_speed", "cruise_sped")
    (repo / "species" / "ghost_catfish.toml").write_text(broken)
    (repo / "notes.toml").write_text("not = 'a species'\n")  # outside species/: not checked
    git(repo, "init", "-q")
    git(repo, "add", ".")
    env = dict(os.environ)
    # One cargo target folder for both runs (and a developer's), so the second builds nothing.
    env.setdefault("PRE_COMMIT_HOME", str(ROOT / "target" / "pre-commit-home"))
    env.setdefault("CARGO_TARGET_DIR", str(ROOT / "target" / "pre-commit"))
    # pre-commit installs with `cargo install`, a release build. What this test proves (the
    # hook is found, run on the right files, its message located) does not depend on the
    # optimiser, which took most of the install's time: build it unoptimised here. A user's
    # hook is still the optimised build.
    env.setdefault("CARGO_PROFILE_RELEASE_OPT_LEVEL", "0")
    env.setdefault("CARGO_PROFILE_RELEASE_DEBUG", "false")
    env.setdefault("CARGO_PROFILE_RELEASE_CODEGEN_UNITS", "16")

    failed = try_repo(repo, env)
    output = failed.stdout + failed.stderr
    assert failed.returncode == 1, output
    assert "species/ghost_catfish.toml:3:" in output, output
    assert "unknown key `cruise_sped`" in output, output
    assert "did you mean `cruise_speed`?" in output, output
    assert "notes.toml" not in output, output

    (repo / "species" / "ghost_catfish.toml").write_text(VALID.replace("glass_catfish", "ghost_catfish"))
    git(repo, "add", ".")
    fixed = try_repo(repo, env)
    assert fixed.returncode == 0, fixed.stdout + fixed.stderr
    assert "Passed" in fixed.stdout, fixed.stdout

    # The binary pre-commit built (`try-repo` installs it in a store it then removes; the
    # build stays in the cargo target folder) is the validator alone: no editor.
    built = pathlib.Path(env["CARGO_TARGET_DIR"]) / "release" / "shoal"
    assert built.is_file(), f"no shoal built at {built}"
    edit = subprocess.run([str(built), "edit"], capture_output=True, text=True, timeout=60)
    assert edit.returncode == 2, edit.stderr
    assert "--features editor" in edit.stderr, edit.stderr
