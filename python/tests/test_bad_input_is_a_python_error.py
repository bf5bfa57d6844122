"""Bad input is a Python exception with the located message, never a crash."""

from pathlib import Path

import pytest

import shoal

MILL = "species/scenes/default.toml"


def test_a_broken_species_file_names_its_file_line_and_key(project: Path):
    tetra = project / "species/neon_tetra.toml"
    tetra.write_text(tetra.read_text().replace("max_speed = 4.2", "max_speed = -4.2"))
    with pytest.raises(ValueError) as error:
        shoal.load_scene(project / MILL)
    message = str(error.value)
    assert "neon_tetra.toml:" in message and "max_speed" in message, message


def test_an_unknown_dotted_key_says_which_and_what_is_near(root: Path):
    scene = shoal.load_scene(root / MILL)
    with pytest.raises(ValueError, match="no key `max_sped`.*max_speed"):
        scene.set("neon_tetra.body.max_sped", 2.0)
    with pytest.raises(ValueError, match="no species `salmon`"):
        scene.set("salmon.body.max_speed", 2.0)
    with pytest.raises(ValueError, match="invalid"):
        scene.set("neon_tetra.body.max_speed", -1.0)
    assert scene.settings == [], "a refused setting leaves the scene as it was"


def test_negative_counts_are_refused(root: Path):
    scene = shoal.load_scene(root / MILL)
    world = shoal.World(scene)
    with pytest.raises(ValueError, match="0 or more"):
        world.step(-5)
    with pytest.raises(ValueError, match="0 or more"):
        shoal.simulate(scene, -1)
    with pytest.raises(ValueError, match="1 or more"):
        shoal.sweep(scene, {"neon_tetra.body.mass": [1.0]}, steps=0)


def test_validate_gives_the_findings_the_cli_gives(root: Path):
    findings = shoal.validate(root / "tests/broken")
    assert len(findings) > 40
    first = findings[0]
    assert first.severity in {"error", "warning"} and first.line > 0 and first.column > 0
    assert first.file.endswith(".toml") and first.code and first.message
    assert shoal.validate(root / "species") == [] or all(f.severity == "warning" for f in shoal.validate(root / "species"))
    with pytest.raises(OSError, match="does not exist"):
        shoal.validate("no/such/folder")
