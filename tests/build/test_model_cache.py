"""The robot models onika check reads are kept across runs (model_cache.py):
a kept model equals a fresh read, and is used only while the URDF's bytes
and the meshes it names are as they were."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from onika import model_cache, robot_model

ROBOTS = Path(__file__).resolve().parents[2] / "examples" / "robots"


@pytest.fixture
def cached(tmp_path, monkeypatch):
    monkeypatch.setenv("ONIKA_CACHE", str(tmp_path / "cache"))
    calls = []
    real = robot_model.read_model

    def counted(*a, **k):
        calls.append(a[0])
        return real(*a, **k)
    monkeypatch.setattr(robot_model, "read_model", counted)
    return calls


@pytest.mark.parametrize("urdf,tip", [("arm6.urdf", ""), ("panda/panda.urdf", "fer_hand")])
def test_a_kept_model_is_the_fresh_one(cached, urdf, tip):
    fresh = model_cache.read_model(str(ROBOTS / urdf), {}, tip)
    kept = model_cache.read_model(str(ROBOTS / urdf), {}, tip)
    assert fresh[1] == () and fresh == kept and fresh[0].joints
    assert cached == [str(ROBOTS / urdf)]   # read once


def test_a_changed_urdf_or_a_missing_mesh_is_read_again(cached, tmp_path):
    panda = tmp_path / "panda"
    shutil.copytree(ROBOTS / "panda", panda)
    urdf = str(panda / "panda.urdf")
    assert model_cache.read_model(urdf, {}, "fer_hand")[1] == ()
    (panda / "meshes" / "link1.stl").unlink()
    model, problems = model_cache.read_model(urdf, {}, "fer_hand")
    assert model is None and {p.code for p in problems} == {"E158"}   # its visual and its collision mesh
    assert len(cached) == 2
    shutil.copy(ROBOTS / "panda" / "meshes" / "link1.stl", panda / "meshes" / "link1.stl")
    Path(urdf).write_text(Path(urdf).read_text().replace("<robot ", "<!-- changed -->\n<robot ", 1))
    assert model_cache.read_model(urdf, {}, "fer_hand")[1] == ()
    assert len(cached) == 3
    # a tip of its own is a model of its own
    model_cache.read_model(urdf, {}, "")
    assert len(cached) == 4
