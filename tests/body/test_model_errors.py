"""Bad model files: one-line InputError naming file and field; `cosim run` exits 2 with one line."""

import subprocess
import sys
from pathlib import Path

import pytest

from body.model import load_model
from common.errors import InputError
from tests.body.edits import edited_copy

ROOT = Path(__file__).resolve().parents[2]
TORSO = ROOT / "body" / "models" / "torso.yaml"
CASES = {
    "missing_bone": (
        "{bone: neck, at: [-0.03, 0.01, 0.04]}",
        "{bone: nape, at: [-0.03, 0.01, 0.04]}",
        "muscles[0].path[0].bone",
        "nape",
    ),
    "negative_radius": (
        "center: [0.0, 0.02, -0.03], radius: 0.045}",
        "center: [0.0, 0.02, -0.03], radius: -0.045}",
        "muscles[4].path[1].wrap.radius",
        "greater than 0",
    ),
}


def broken(tmp_path, old, new):
    return edited_copy(TORSO, tmp_path / "torso.yaml", old, new)


@pytest.mark.parametrize("case", CASES)
def test_input_error(tmp_path, case):
    old, new, field, words = CASES[case]
    p = broken(tmp_path, old, new)
    with pytest.raises(InputError) as e:
        load_model(p)
    assert e.value.field == field and str(p) in str(e.value) and words in str(e.value)
    assert "\n" not in str(e.value)


def test_wrap_must_sit_between_points(tmp_path):
    p = broken(
        tmp_path,
        "  - {bone: neck, at: [-0.03, 0.01, 0.04]}",
        "  - {wrap: {bone: neck, type: sphere, center: [0, 0, 0], radius: 0.01}}",
    )
    with pytest.raises(InputError, match=r"path\[0\]"):
        load_model(p)


def test_cosim_run_exits_2_with_one_line(tmp_path):
    old, new, field, _ = CASES["negative_radius"]
    model = broken(tmp_path, old, new)
    sc = tmp_path / "sc.yaml"
    sc.write_text(f"name: bad\nduration: 0.03\nbody: {{engine: dart, model: {model.name}}}\n")
    r = subprocess.run(
        [sys.executable, "-m", "cosim", "run", str(sc), "--out", str(tmp_path / "out"), "--no-progress"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and field in lines[0], r.stderr
