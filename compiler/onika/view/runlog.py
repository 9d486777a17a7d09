"""A finished run for the workbench: `onika view RUN.csv [--frames DIR]`.

The log is read by `onika plot`'s reader (plot.load_run), so the page and the
figures agree on what a run log is. Long runs are thinned for the page: every
column keeps at most MAX_POINTS points, always including its first and last.
Frames are the PNGs of `--render DIR`, each with the program's time in its
text chunk (video.png_text).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

from ..plot import PlotError, load_run
from ..video import png_text

MAX_POINTS = 4000


def _finite(v: float) -> Optional[float]:
    return v if math.isfinite(v) else None


def run_json(path: Path) -> dict:
    """Raises PlotError for a log that cannot be read (with the reason)."""
    run = load_run(path)
    n = len(run.time)
    step = max(1, math.ceil(n / MAX_POINTS))
    keep = list(range(0, n, step))
    if keep[-1] != n - 1:
        keep.append(n - 1)
    meta = run.meta
    return {"file": path.name,
            "application": meta.get("application"),
            "clock": meta.get("clock"), "mode": meta.get("mode"),
            "complete": meta.get("complete"), "end": meta.get("end"),
            "rows": n, "shown_rows": len(keep),
            "time": [run.time[i] for i in keep],
            "columns": [{"name": c.name, "variable": c.variable, "element": c.element_name or c.element,
                         "unit": c.unit, "values": [_finite(c.values[i]) for i in keep]}
                        for c in run.columns.values()],
            "transitions": [t for t in meta.get("transitions", []) if isinstance(t, dict)],
            "operator_actions": [a for a in meta.get("operator_actions", []) if isinstance(a, dict)],
            "messages": [m for m in meta.get("messages", []) if isinstance(m, dict)][:500]}


def frames_json(folder: Optional[Path]) -> list[dict]:
    """The frames of a render folder, in time order: [{name, time}]."""
    if folder is None:
        return []
    out = []
    for f in sorted(folder.glob("*.png")):
        text = png_text(f)
        try:
            out.append({"name": f.name, "time": float(text.get("time")), "job": text.get("job")})
        except (TypeError, ValueError):
            continue
    return sorted(out, key=lambda x: (x["time"], x["name"]))


__all__ = ["PlotError", "frames_json", "run_json"]
