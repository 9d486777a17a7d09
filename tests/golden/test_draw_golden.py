"""Golden SVGs of `onika draw`, compared byte for byte (tests/golden/svg/).

The SVG is laid out by Graphviz's dot, so the expected files hold for the
Graphviz of the set-up (Debian's graphviz) and its fonts. To refresh them
after a deliberate change to the drawings, run

    ONIKA_UPDATE_GOLDEN=1 .venv/bin/python -m pytest -q tests/golden

(the switch of the generated C's golden files), look at the pictures, and
read `git diff tests/golden` before committing them.
"""

from __future__ import annotations

import difflib
import os
from pathlib import Path

import pytest

from conftest import ROOT
from onika.check import Workspace
from onika.draw import draw_document, render

HERE = Path(__file__).parent / "svg"
CASES = ["examples/jobs/move_to.job.yaml", "examples/apps/tour.app.yaml"]
UPDATE = os.environ.get("ONIKA_UPDATE_GOLDEN") == "1"


@pytest.mark.parametrize("doc", CASES, ids=lambda d: Path(d).name)
def test_drawing_matches_golden_svg(doc: str):
    path = ROOT / doc
    ws = Workspace([path], env={}, cwd=ROOT)
    source, what = draw_document(ws, path)
    assert source is not None, what
    svg = render(source, "svg").decode("utf-8")
    golden = HERE / (Path(doc).name.split(".")[0] + "." + Path(doc).name.split(".")[1] + ".svg")
    if UPDATE:
        golden.write_text(svg, encoding="utf-8")
    want = golden.read_text(encoding="utf-8")
    if svg != want:
        diff = "".join(difflib.unified_diff(want.splitlines(True), svg.splitlines(True),
                                            f"expected/{golden.name}", f"drawn/{golden.name}", n=1))
        pytest.fail(f"{golden.name} differs from its golden file (ONIKA_UPDATE_GOLDEN=1 refreshes it):\n{diff[:4000]}")
