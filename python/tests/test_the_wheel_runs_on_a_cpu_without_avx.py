"""The wheel is built for a portable CPU baseline, not for the machine that built it: its
extension loads and steps a world on an emulated CPU without AVX (QEMU's `Nehalem`,
x86-64-v2, the baseline NumPy itself needs). A wheel built with `target-cpu=native` on an
AVX machine dies there with an illegal instruction."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

STEP_A_WORLD = """
import shoal
world = shoal.World(shoal.load_scene("species/scenes/default.toml"))
world.step(3)
print("stepped", world.steps, len(world))
"""


def test_the_extension_runs_without_avx(root: Path):
    if sys.platform != "linux" or not sys.maxsize > 2**32:
        pytest.fail("this check emulates an x86-64 Linux CPU")
    qemu = shutil.which("qemu-x86_64")
    assert qemu, "qemu-x86_64 (Debian's qemu-user) is needed: .ci/run installs it"
    # NumPy's OpenBLAS picks its kernels from the CPU it detects, and under QEMU's user
    # mode (Debian's 7.2, on an AMD EPYC host) it detects `Nehalem` as Haswell
    # (OPENBLAS_VERBOSE=2 says "Core: Haswell") and dies in an AVX kernel at `import
    # numpy`: told the core, it runs the kernels of the CPU emulated, as the extension does.
    env = dict(os.environ, OPENBLAS_CORETYPE="Nehalem")
    done = subprocess.run([qemu, "-cpu", "Nehalem", sys.executable, "-c", STEP_A_WORLD],
                          cwd=root, env=env, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, f"exit {done.returncode}: {done.stderr[-2000:]}"
    assert done.stdout.startswith("stepped 3 "), done.stdout
