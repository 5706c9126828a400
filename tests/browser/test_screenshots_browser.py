"""scripts/screenshots.py makes every README and documentation screenshot from the running
dashboard (issue 23 item 6): each a PNG of its stated size, with something drawn on it."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from .conftest import CHROMIUM, ROOT

SCRIPT = ROOT / "scripts" / "screenshots.py"


def _script():
    """scripts/screenshots.py as a module (scripts/ is no package)."""
    spec = importlib.util.spec_from_file_location("crosslink_screenshots", SCRIPT)
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclass looks itself up there
    spec.loader.exec_module(module)
    return module


def test_the_script_writes_every_screenshot_and_each_shows_the_page(tmp_path: Path):
    if not Path(CHROMIUM).exists():
        pytest.fail(f"Chromium not found at {CHROMIUM}: `apt-get install -y "
                    "--no-install-recommends chromium fonts-liberation`")  # fmt: skip
    shots = _script()
    # a process of its own, as a maintainer runs it: Playwright's sync API refuses to start
    # inside the asyncio loop that the other browser tests' session leaves running
    done = subprocess.run([sys.executable, str(SCRIPT), "--out", str(tmp_path), "--chromium",
                           CHROMIUM], cwd=ROOT, capture_output=True, text=True,
                          timeout=600)  # fmt: skip
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]

    expected = {shot.name: shot.pixels for shot in shots.SHOTS}
    written = [p for p in tmp_path.iterdir() if p.suffix == ".png"]
    assert {p.name for p in written} == set(expected) == {
        "explore.png", "explore-phone.png", "overview.png", "design-pareto.png"}  # fmt: skip
    # the images README.md and docs/ show are the ones the script makes
    shown = (ROOT / "README.md").read_text() + "".join(
        p.read_text() for p in (ROOT / "docs").rglob("*.md") if "_build" not in p.parts
    )
    assert all(f"_static/{name}" in shown for name in expected)
    for name, size in expected.items():
        path = tmp_path / name
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
        with Image.open(path) as image:
            assert image.format == "PNG"
            assert image.size == size, name
            rgb = np.asarray(image.convert("RGB"), dtype=np.int32)
        packed = (rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2]
        colours, counts = np.unique(packed, return_counts=True)
        pixels = size[0] * size[1]
        background = counts.max()
        vivid = np.count_nonzero(rgb.max(axis=2) - rgb.min(axis=2) > 60)
        # not blank: text, widgets and charts in colour (measured: 1,000-9,000 colours, a
        # white background on 65-74 % of the pixels, 0.7-2.2 % vivid pixels)
        assert len(colours) > 300, (name, len(colours))
        assert background < 0.9 * pixels, (name, background / pixels)
        assert vivid > 0.002 * pixels, (name, vivid / pixels)
