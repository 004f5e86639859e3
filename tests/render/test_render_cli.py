"""``ei-run render=png|gif`` writes its pictures into the job's output directory."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from matplotlib import image
from PIL import Image


def ei_run() -> str:
    beside = Path(sys.executable).with_name("ei-run")
    found = str(beside) if beside.exists() else shutil.which("ei-run")
    if found is None:
        pytest.fail("ei-run is not installed beside the interpreter or on PATH")
    return found


@pytest.mark.parametrize("kind", ["png", "gif"])
def test_render_writes_the_pictures(tmp_path, kind):
    env = {**os.environ, "SKBUILD_EDITABLE_VERBOSE": "0"}
    done = subprocess.run(
        [ei_run(), f"render={kind}", "robots=5", "duration=10", "window=5", f"hydra.run.dir={tmp_path}/job"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    job = tmp_path / "job"
    height, width = image.imread(job / "final.png").shape[:2]
    assert width > 100 and height > 100
    assert (job / "results.jsonl").read_text().count("\n") == 1
    pictures = [job / "final.png"] + ([job / "run.gif"] if kind == "gif" else [])
    assert f"  pictures: {', '.join(str(p) for p in pictures)}" in done.stdout  # the summary says where
    if kind == "gif":
        with Image.open(job / "run.gif") as gif:
            assert gif.n_frames > 1  # spread over the 10 s run
    else:
        assert not (job / "run.gif").exists()
