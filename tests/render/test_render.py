"""Renders of the robot (issue 15, --render): the tour built by `onika
build`, run headless; its robot interface draws frames offscreen through
EGL (Mesa, surfaceless: no display) on a thread of its own.  The frames
exist, are PNG images whose pixels change as the arm moves, and carry the
job's name (written on the image, and as a PNG text chunk that a test can
read); --render-at-transitions writes one still as each job begins."""

from __future__ import annotations

import struct
import subprocess
import zlib
from pathlib import Path

import pytest

from conftest import ROOT, run_onika


@pytest.fixture(scope="module")
def tour(tmp_path_factory):
    out = tmp_path_factory.mktemp("render") / "tour"
    r = run_onika(["build", ROOT / "examples" / "apps" / "tour.app.yaml", "-o", out], timeout=600)
    assert r.returncode == 0, r.stderr
    return out / "tour"


def png(path: Path) -> tuple[dict, bytes, int, int]:
    """The text chunks, the raw (filtered) pixel rows, the width and height."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, text, idat, w, h = 8, {}, b"", 0, 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        crc, = struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])
        assert crc == zlib.crc32(kind + body) & 0xffffffff, f"{path}: bad CRC in {kind}"
        if kind == b"IHDR":
            w, h = struct.unpack(">II", body[:8])
        elif kind == b"tEXt":
            k, v = body.split(b"\0", 1)
            text[k.decode()] = v.decode()
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    return text, zlib.decompress(idat), w, h


def render(tour, tmp_path, *args):
    r = subprocess.run([str(tour), *args], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    if "--render: " in r.stderr and ("EGL" in r.stderr or "OpenGL" in r.stderr):
        pytest.skip("no offscreen OpenGL here: " + r.stderr.strip().splitlines()[-2])
    return r


def test_frames_follow_the_arm_and_carry_the_job(tour, tmp_path):
    r = render(tour, tmp_path, "--realtime", "--render", "frames", "--render-rate", "10", "--duration", "2.2")
    assert r.returncode == 5, r.stderr           # --duration before the tour's end
    frames = sorted((tmp_path / "frames").glob("frame_*.png"))
    assert len(frames) >= 15, [f.name for f in frames]   # 10 a second for 2.2 s, a few may be dropped
    first, last = png(frames[0]), png(frames[-1])
    assert first[2:] == (640, 480) and len(first[1]) == 480 * (640 * 3 + 1)
    assert first[1] != last[1], "the arm moved, but the first and last frames are the same"
    assert first[0]["job"] == "move_to" and float(first[0]["time"]) < 0.2
    jobs = {png(f)[0]["job"] for f in frames}
    assert jobs == {"move_to", "hold"}, jobs     # move_to ends at 1.5 s
    times = [float(png(f)[0]["time"]) for f in frames]
    assert times == sorted(times) and times[-1] > 1.9


def test_a_still_as_each_job_begins(tour, tmp_path):
    r = render(tour, tmp_path, "--render", "out/shots", "--render-at-transitions")
    assert r.returncode == 0, r.stderr
    stills = sorted(p.name for p in (tmp_path / "out" / "shots").glob("still_*.png"))
    assert stills == ["still_001_move_to.png", "still_002_hold.png", "still_003_move_to.png", "still_004_hold.png",
                      "still_005_move_to.png", "still_006_home.png"], stills
    text = png(tmp_path / "out" / "shots" / "still_006_home.png")[0]
    assert text["job"] == "home" and float(text["time"]) > 5


def test_bad_render_options(tour, tmp_path):
    r = subprocess.run([str(tour), "--render-rate", "10"], cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 2 and "--render-rate and --render-at-transitions need --render DIR" in r.stderr
    r = subprocess.run([str(tour), "--render", "x", "--render-rate", "0"], cwd=tmp_path, capture_output=True,
                       text=True)
    assert r.returncode == 2 and "--render-rate needs frames per second" in r.stderr
    (tmp_path / "afile").write_text("")
    r = subprocess.run([str(tour), "--render", "afile/frames"], cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 4, r.stderr
    assert "--render afile/frames: afile is not a folder" in r.stderr


def test_a_video_of_the_frames(tour, tmp_path):
    r = render(tour, tmp_path, "--realtime", "--render", "frames", "--render-rate", "10", "--duration", "1.2")
    assert r.returncode == 5, r.stderr
    n = len(list((tmp_path / "frames").glob("frame_*.png")))
    for name in ("run.mp4", "run.gif"):
        v = run_onika(["video", tmp_path / "frames", "-o", tmp_path / name])
        assert v.returncode == 0, v.stderr
        assert f"({n} frames at 10 a second)" in v.stderr, v.stderr
    probe = subprocess.run(["ffprobe", "-v", "error", "-show_entries", "format=duration:stream=width,height",
                            "-of", "default=nw=1", str(tmp_path / "run.mp4")], capture_output=True, text=True)
    facts = dict(line.split("=", 1) for line in probe.stdout.split())
    assert facts["width"] == "640" and facts["height"] == "480", probe.stdout
    assert abs(float(facts["duration"]) - n / 10) < 0.15, probe.stdout
    bad = run_onika(["video", tmp_path / "frames", "-o", tmp_path / "run.avi"])
    assert bad.returncode == 2 and "an .mp4 or a .gif" in bad.stderr
    empty = tmp_path / "empty"
    empty.mkdir()
    bad = run_onika(["video", empty, "-o", tmp_path / "x.mp4"])
    assert bad.returncode == 2 and "has no frames" in bad.stderr


def test_rendering_beside_the_control_thread_is_race_free(tmp_path):
    """The tour built with ThreadSanitizer, rendering in real time: the
    control thread and the render thread share only the triple buffer and
    the stills' queue (atomics), and TSan finds no race (Mesa's own threads,
    not built for TSan, are left out: tsan-mesa.supp)."""
    out = tmp_path / "tsan"
    b = run_onika(["build", ROOT / "examples" / "apps" / "tour.app.yaml", "-o", out, "--sanitize", "thread"],
                  timeout=900)
    assert b.returncode == 0, b.stderr
    r = subprocess.run([str(out / "tour"), "--realtime", "--render", "fr", "--render-rate", "10",
                        "--render-at-transitions", "--duration", "1.6"], cwd=tmp_path, capture_output=True, text=True,
                       timeout=300, env={**__import__("os").environ, "TSAN_OPTIONS":
                                         f"halt_on_error=1 suppressions={Path(__file__).parent / 'tsan-mesa.supp'}"})
    if "--render: " in r.stderr and "EGL" in r.stderr:
        pytest.skip("no offscreen OpenGL here")
    assert "WARNING: ThreadSanitizer" not in r.stderr, r.stderr
    assert r.returncode == 5, r.stderr
    assert len(list((tmp_path / "fr").glob("frame_*.png"))) >= 8
    assert (tmp_path / "fr" / "still_002_hold.png").is_file()


def test_the_strip_illustrated_by_the_run(tour, tmp_path):
    """onika draw APP --with-stills DIR: under each action icon of the tour's
    strip, the still of that job as it began, in the run's order."""
    r = render(tour, tmp_path, "--render", "shots", "--render-at-transitions")
    assert r.returncode == 0, r.stderr
    d = run_onika(["draw", ROOT / "examples" / "apps" / "tour.app.yaml", "--with-stills", tmp_path / "shots",
                   "-o", tmp_path / "strip.svg"])
    assert d.returncode == 0, d.stderr
    import xml.etree.ElementTree as ET
    svg = ET.parse(tmp_path / "strip.svg").getroot()
    hrefs = [e.get("{http://www.w3.org/1999/xlink}href") for e in svg.iter("{http://www.w3.org/2000/svg}image")]
    assert hrefs == [f"shots/still_{k:03d}_{j}.png" for k, j in
                     enumerate(["move_to", "hold", "move_to", "hold", "move_to", "home"], 1)], hrefs
    none = run_onika(["draw", ROOT / "examples" / "apps" / "tour.app.yaml", "--with-stills", tmp_path,
                      "-o", tmp_path / "x.svg"])
    assert none.returncode == 2 and "no stills (still_NNN_JOB.png) there" in none.stderr


def _stl_block(path: Path, s: float = 0.05) -> None:
    """A cube of side 2s as a binary STL file."""
    v = [(-s, -s, -s), (s, -s, -s), (s, s, -s), (-s, s, -s), (-s, -s, s), (s, -s, s), (s, s, s), (-s, s, s)]
    f = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4), (2, 3, 7), (2, 7, 6), (1, 2, 6),
         (1, 6, 5), (0, 4, 7), (0, 7, 3)]
    data = b"\0" * 80 + struct.pack("<I", len(f))
    for tri in f:
        data += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *v[i]) for i in tri) + b"\0\0"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)


@pytest.mark.parametrize("mesh", ["meshes/block.stl", "package://arm3_description/meshes/block.stl", "nowhere.stl"])
def test_a_urdf_mesh_is_found_relative_to_the_urdf(tmp_path, mesh):
    """A URDF's <mesh filename> is found as ROS users expect: relative to the
    URDF's folder (MuJoCo 2.2 alone keeps only the file's name), or, for a
    package:// path, in the package around it (urdf/ and meshes/ side by
    side).  A mesh that is nowhere is E158 for onika check, and a clear
    start-up error for a program whose mesh went away after the build."""
    pkg = tmp_path / "arm3_description"
    urdf_dir = pkg / "urdf" if mesh.startswith("package://") else pkg
    _stl_block(pkg / "meshes" / "block.stl")
    text = (ROOT / "examples" / "robots" / "arm3.urdf").read_text()
    old = '<geometry><cylinder radius="0.09" length="0.1"/></geometry>'
    assert old in text
    urdf_dir.mkdir(parents=True, exist_ok=True)
    (urdf_dir / "arm3_mesh.urdf").write_text(text.replace(old, f'<geometry><mesh filename="{mesh}" scale="1.8 1.8 1"/>'
                                                             "</geometry>", 1))
    model = (urdf_dir / "arm3_mesh.urdf").relative_to(tmp_path)
    job = (ROOT / "examples" / "jobs" / "hold.job.yaml").read_text().replace("../robots/arm3.urdf", str(model))
    (tmp_path / "hold_mesh.job.yaml").write_text(job.replace("name: hold\n", "name: hold_mesh\n"))
    (tmp_path / "mesh.app.yaml").write_text("kind: application\nname: mesh\nsummary: Hold a mesh-based arm.\n"
                                            "subsystems:\n  - name: arm\n    icons:\n      - job: hold_mesh\n"
                                            "      - {object: duration, value: 0.2}\n")
    if mesh == "nowhere.stl":  # onika check finds it missing (E158), where the program would look
        b = run_onika(["build", tmp_path / "mesh.app.yaml", "-o", tmp_path / "out"], timeout=600)
        assert b.returncode != 0 and "error[E158]: mesh 'nowhere.stl' not found" in b.stderr, b.stderr
        assert str(urdf_dir / "nowhere.stl") in b.stderr
        _stl_block(urdf_dir / "nowhere.stl")  # there while building, gone when the program starts
    b = run_onika(["build", tmp_path / "mesh.app.yaml", "-o", tmp_path / "out"], timeout=600)
    assert b.returncode == 0, b.stderr
    if mesh == "nowhere.stl":
        (urdf_dir / "nowhere.stl").unlink()
    r = render(tmp_path / "out" / "mesh", tmp_path, "--render", "fr", "--render-at-transitions")
    if mesh == "nowhere.stl":
        assert r.returncode == 4, r.stderr
        assert "mesh 'nowhere.stl' not found (looked for it relative to the URDF's folder)" in r.stderr
        return
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "fr" / "still_001_hold_mesh.png").is_file()
