"""The README's Dask snippet, run as written (its own `__main__` guard and start
method, two workers on loopback), from the repository's root."""

import re
import subprocess
import sys
from pathlib import Path

import pytest


def test_the_readme_dask_snippet_runs_as_written(root: Path, tmp_path: Path):
    pytest.importorskip("distributed")
    readme = (root / "README.md").read_text()
    section = readme.split("## From Python", 1)[1]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    snippet = next(b for b in blocks if "LocalCluster" in b)
    assert 'if __name__ == "__main__":' in snippet
    script = tmp_path / "dask_snippet.py"
    script.write_text(snippet)
    done = subprocess.run([sys.executable, str(script)], cwd=root, capture_output=True,
                          text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "[5 rows x 13 columns]" in done.stdout, done.stdout
