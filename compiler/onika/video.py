"""`onika video DIR -o run.mp4|.gif`: the frames a program rendered with
`--render DIR` (frame_000001.png, ...) assembled by ffmpeg (Debian's), at
the rate they were rendered (the program's time in each frame's PNG text
chunk `time`), unless --fps says otherwise."""

from __future__ import annotations

import shutil
import struct
import subprocess
import zlib
from pathlib import Path
from typing import Optional


class VideoError(Exception):
    """A message for the user (what is wrong, and what to do)."""


def png_text(path: Path) -> dict[str, str]:
    """The tEXt chunks of a PNG file ({} when it has none or is not a PNG)."""
    data = path.read_bytes()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return {}
    pos, text = 8, {}
    while pos + 12 <= len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"tEXt" and b"\0" in body:
            k, v = body.split(b"\0", 1)
            text[k.decode("latin-1")] = v.decode("latin-1")
        if kind == b"IEND":
            break
        pos += 12 + n
    return text


def frames_of(folder: Path) -> list[Path]:
    if not folder.is_dir():
        raise VideoError(f"{folder} is not a folder (give the folder of a program's --render DIR)")
    frames = sorted(folder.glob("frame_*.png"))
    if not frames:
        raise VideoError(f"{folder} has no frames (frame_*.png): make them with PROGRAM --render {folder}")
    return frames


def rendered_fps(frames: list[Path]) -> float:
    """Frames per second of the program's time, from the frames' own times
    (the median step between them); 30 when that cannot be told."""
    times = []
    for f in frames[:50]:
        t = png_text(f).get("time")
        try:
            times.append(float(t))
        except (TypeError, ValueError):
            pass
    steps = sorted(b - a for a, b in zip(times, times[1:]) if b > a)
    if not steps:
        return 30.0
    return round(1.0 / steps[len(steps) // 2], 3)


def make_video(folder: Path, out: Path, fps: Optional[float] = None) -> tuple[int, float]:
    """Write the video; returns (frames, fps)."""
    frames = frames_of(folder)
    kind = out.suffix.lower()
    if kind not in (".mp4", ".gif"):
        raise VideoError(f"{out}: the video is an .mp4 or a .gif file")
    ffmpeg = shutil.which("ffmpeg")
    if not ffmpeg:
        raise VideoError("ffmpeg is not installed (Debian package ffmpeg; `make setup` installs it)")
    rate = fps if fps else rendered_fps(frames)
    # the frames in order, by name (a numbered sequence may have gaps: frames that were dropped)
    listing = out.with_name(out.name + ".frames.txt")
    listing.write_text("".join(f"file '{f.resolve()}'\nduration {1.0 / rate:.6f}\n" for f in frames))
    cmd = [ffmpeg, "-y", "-loglevel", "error", "-f", "concat", "-safe", "0", "-i", str(listing)]
    if kind == ".mp4":
        cmd += ["-vf", f"fps={rate},pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p"]
    else:
        cmd += ["-vf", f"fps={min(rate, 25)},split[a][b];[a]palettegen[p];[b][p]paletteuse"]
    cmd.append(str(out))
    try:
        r = subprocess.run(cmd, capture_output=True, text=True)
    finally:
        listing.unlink(missing_ok=True)
    if r.returncode != 0:
        raise VideoError(f"ffmpeg could not make {out}: {r.stderr.strip() or 'exit ' + str(r.returncode)}")
    return len(frames), rate
