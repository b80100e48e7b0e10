"""Opening stratgraph's HTML pages in headless Chromium (the system browser, through
Playwright) and reading what they show: console errors, requests, canvas pixels, the
highlighted parts of the strategy graph.

The browser is Debian's ``chromium`` (``apt-get install chromium``) at
:data:`CHROMIUM`; Playwright's own browser download is never used.
"""

from __future__ import annotations

import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

from playwright.sync_api import Browser, Page, Playwright

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]
VIEWPORT = {"width": 1400, "height": 800}
#: Canvas signature: the canvas averaged over a grid of CELLS x CELLS cells (RGB).
CELLS = 48

_SIGNATURE = """(cells) => {
  const cv = document.getElementById("c"), d = cv.getContext("2d").getImageData(0, 0, cv.width, cv.height).data;
  const out = new Array(cells * cells * 3).fill(0), n = new Array(cells * cells).fill(0);
  let coloured = 0;
  for (let y = 0; y < cv.height; y++) for (let x = 0; x < cv.width; x++) {
    const i = (y * cv.width + x) * 4, r = d[i], g = d[i + 1], b = d[i + 2];
    const hi = Math.max(r, g, b), lo = Math.min(r, g, b);
    if (hi - lo > 40 || hi < 120) coloured++;
    const c = Math.floor(y * cells / cv.height) * cells + Math.floor(x * cells / cv.width);
    out[3 * c] += r; out[3 * c + 1] += g; out[3 * c + 2] += b; n[c]++;
  }
  return {coloured: coloured / (cv.width * cv.height), cells: out.map((v, k) => v / Math.max(n[Math.floor(k / 3)], 1))};
}"""


def launch(playwright: Playwright) -> Browser:
    """Headless system Chromium, without network services of its own."""
    return playwright.chromium.launch(executable_path=CHROMIUM, args=ARGS)


@dataclass
class OpenPage:
    """A page with every console error and every request it made recorded."""

    page: Page
    errors: list[str] = field(default_factory=list)
    requests: list[str] = field(default_factory=list)

    def canvas(self) -> dict:
        """``coloured``: share of canvas pixels that are saturated or dark (not floor or grid);
        ``cells``: the canvas averaged over a grid, to compare two drawings."""
        return self.page.evaluate(_SIGNATURE, CELLS)

    def move_slider(self, frame: int) -> None:
        """Move the timeline to ``frame`` as a user does (value, then an input event)."""
        self.page.eval_on_selector("#slider", "(e, f) => { e.value = f; e.dispatchEvent(new Event('input')); }",
                                   frame)

    def text(self, selector: str) -> str:
        return self.page.eval_on_selector(selector, "e => e.textContent")

    def highlighted(self) -> tuple[list[str], list[str]]:
        """Titles of the graph's highlighted nodes and arcs (as Graphviz names them)."""
        nodes = self.page.eval_on_selector_all("#graph g.node.current > title", "es => es.map(e => e.textContent)")
        arcs = self.page.eval_on_selector_all("#graph g.edge.active > title", "es => es.map(e => e.textContent)")
        return nodes, arcs


def open_page(browser: Browser, path: Path) -> OpenPage:
    page = browser.new_page(viewport=VIEWPORT)
    opened = OpenPage(page)
    page.on("console", lambda m: opened.errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: opened.errors.append(str(e)))
    page.on("request", lambda r: opened.requests.append(r.url))
    page.goto(path.resolve().as_uri())
    page.wait_for_function("document.getElementById('c').width > 0")
    return opened


def stratgraph(*args: str, cwd: Path) -> None:
    """Run a stratgraph command as a user does; AssertionError with its output if it fails."""
    done = subprocess.run([sys.executable, "-m", "stratgraph_cli", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=600)
    assert done.returncode == 0, f"stratgraph {' '.join(args)}: {done.stderr or done.stdout}"


def plan_and_export(folder: Path, strategy: str, scene: str, seed: int = 0) -> tuple[Path, Path]:
    """(trajectory JSON, exported HTML) of a library strategy planned in an example scene."""
    source = ROOT / "library" / "strategies" / strategy
    trajectory = folder / (Path(strategy).stem + ".traj.json")
    page = folder / (Path(strategy).stem + ".html")
    stratgraph("plan", str(source), "--scene", str(ROOT / "examples" / "scenes" / scene), "--seed", str(seed),
               "-o", str(trajectory), cwd=folder)
    stratgraph("export", str(trajectory), str(source), "-o", str(page), cwd=folder)
    return trajectory, page
