"""The run and campaign reports in headless Chromium: layout fits, images load, the video plays.

Debian's ``chromium`` (``/usr/bin/chromium``; ``scripts/test.sh`` installs it when missing)
driven by Playwright. The pages are opened from disk (``file://``), as a user opens a report;
the run and campaign folders are built with the project's writers from synthetic data
(``support/report_dirs.py``), the replay video and poster from synthetic frames.
"""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any
from urllib.parse import unquote, urlparse

import pytest

from aeroroof.analysis.figures import FIG_DPI, LAPTOP_CONTENT_PX, MIN_FONT_PX
from aeroroof.analysis.html import CSS_PX_PER_IN, fmt_bytes
from aeroroof.analysis.report import write_run_report
from aeroroof.analysis.report_replay import MCAP_FILE, POSTER_FILE, VIDEO_FILE
from aeroroof.campaign.plots import plot_error_boxes, plot_nails_per_test, plot_rates
from aeroroof.campaign.store import ResultTable, read_tables
from aeroroof.config.loader import load_mission
from support.report_dirs import make_campaign_dir, make_poster_gif, make_run_dir, make_video_mp4

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--no-sandbox",  # tests often run as root in a container, where the sandbox cannot start
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
]
WIDTHS = (1400, 1280, 1000)
"""Viewport widths (CSS px): the issue's 1400, and laptop widths."""
VIEW_HEIGHT = 900
VIDEO_FRAMES, VIDEO_FPS, VIDEO_SIZE = 24, 12, (160, 120)
"""The synthetic clip: 24 frames at 12 fps is 2.0 s."""
MIN_FIGURE_PX = 600
"""No report figure is shown narrower than this (CSS px) at the widths above."""
LOAD_TIMEOUT_MS = 20_000
"""Longest wait for the video's metadata or playback (a wait, not an assertion on speed)."""


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    """Headless Chromium, or a skip that says why it cannot run here."""
    sync_api = pytest.importorskip("playwright.sync_api", reason="playwright is in the test extra")
    if not CHROMIUM.is_file():
        pytest.skip(f"{CHROMIUM} is missing (scripts/test.sh installs Debian's chromium)")
    with sync_api.sync_playwright() as pw:
        try:
            b = pw.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        except sync_api.Error as err:
            pytest.skip(f"{CHROMIUM} does not start: {str(err).splitlines()[0]}")
        yield b
        b.close()


@pytest.fixture(scope="module")
def reports(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """A run with its replay files and a campaign, both reports written."""
    root = tmp_path_factory.mktemp("reports")
    run, run_fonts = make_run_dir(root / "run")
    make_video_mp4(run / VIDEO_FILE, VIDEO_FRAMES, VIDEO_FPS, VIDEO_SIZE)
    make_poster_gif(run / POSTER_FILE, size=VIDEO_SIZE)
    (run / MCAP_FILE).write_bytes(b"\x89MCAP0\r\n" + bytes(64))  # only linked, never parsed
    camp = make_campaign_dir(root / "camp")
    nails = read_tables(camp)[ResultTable.NAILS]
    plots = root / "plots"
    plots.mkdir()
    camp_fonts = [
        plot_error_boxes(nails, plots / "b.png"),
        plot_nails_per_test(nails, load_mission(), plots / "n.png"),
        plot_rates(nails, plots / "r.png"),
    ]
    return {
        "run": write_run_report(run),
        "camp": camp / "report.html",
        "fonts": run_fonts + camp_fonts,
        "root": root,
    }


def _open(browser: Any, page_file: Path, width: int) -> tuple[Any, list[str]]:
    """Open a page at ``width``; returns it and the list its console errors go to."""
    page = browser.new_page(viewport={"width": width, "height": VIEW_HEIGHT})
    errors: list[str] = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("requestfailed", lambda r: errors.append(f"{r.url}: {r.failure}"))
    page.goto(page_file.as_uri(), wait_until="load")
    return page, errors


_LAYOUT_JS = """() => {
  const vw = document.documentElement.clientWidth;
  const boxes = [...document.querySelectorAll('.tw')].map(b => {
    const r = b.getBoundingClientRect();
    const before = b.scrollLeft;
    b.scrollLeft = 40;
    const moved = b.scrollLeft - before;
    b.scrollLeft = before;
    return {left: r.left, right: r.right, client: b.clientWidth, scroll: b.scrollWidth,
            table: b.querySelector('table').getBoundingClientRect().width,
            overflow: getComputedStyle(b).overflowX, moved: moved};
  });
  const imgs = [...document.querySelectorAll('img')].map(i => ({
    complete: i.complete, natural: i.naturalWidth, shown: i.getBoundingClientRect().width,
    right: i.getBoundingClientRect().right, png: i.src.startsWith('data:image/png'),
    gif: i.src.startsWith('data:image/gif')}));
  return {vw: vw, page: document.documentElement.scrollWidth, scrollX: window.scrollX,
          body: document.body.clientWidth, boxes: boxes, imgs: imgs};
}"""


@pytest.mark.parametrize("width", WIDTHS)
@pytest.mark.parametrize("which", ["run", "camp"])
def test_report_layout_fits_the_window(browser, reports, which: str, width: int) -> None:
    page, errors = _open(browser, reports[which], width)
    try:
        lay = page.evaluate(_LAYOUT_JS)
    finally:
        page.close()
    vw = lay["vw"]
    assert width - 20 <= vw <= width  # the window less a vertical scrollbar, if one is drawn
    assert lay["page"] <= vw, "the page itself scrolls sideways"
    assert lay["scrollX"] == 0
    assert lay["boxes"], "the report has tables"
    scrolled = 0
    for b in lay["boxes"]:
        assert b["left"] >= 0 and b["right"] <= vw and b["client"] <= vw, b
        if b["table"] > b["client"] + 1:  # wider than its box: the box scrolls, not the page
            assert b["overflow"] in ("auto", "scroll"), b
            assert b["scroll"] > b["client"] and b["moved"] > 0, b
            scrolled += 1
    if which == "camp":  # the per-condition table has 26 columns: it cannot fit, so it scrolls
        assert scrolled >= 1
    content = lay["body"]  # the body's content box: the page width less its padding
    for img in lay["imgs"]:
        assert img["complete"] and img["natural"] > 0, img
        assert img["right"] <= vw, img
    figures = [i for i in lay["imgs"] if i["png"]]
    assert len(figures) == 3
    for img in figures:
        physical = img["natural"] / FIG_DPI * CSS_PX_PER_IN  # its width at 96 CSS px per inch
        assert img["shown"] >= min(physical, content) - 1, img  # shrunk only by the page
        assert img["shown"] >= MIN_FIGURE_PX, img
    if which == "run":
        gifs = [i for i in lay["imgs"] if i["gif"]]
        assert [g["natural"] for g in gifs] == [VIDEO_SIZE[0]]  # the poster, at its size
    assert errors == []


def test_figures_text_is_legible_at_laptop_width(reports) -> None:
    """Every figure's smallest text, shown in a 1000 px window, is MIN_FONT_PX or more."""
    fonts = reports["fonts"]
    assert len(fonts) == 6
    assert min(fonts) >= MIN_FONT_PX, fonts
    assert LAPTOP_CONTENT_PX <= 1000 - 2 * 16  # the window less the body's padding


_VIDEO_JS = """async () => {
  const v = document.querySelector('video');
  await v.play();
  return {muted: v.muted, inline: v.playsInline, controls: v.controls, w: v.videoWidth,
          h: v.videoHeight, duration: v.duration, src: v.currentSrc};
}"""


def _play(browser: Any, page_file: Path) -> tuple[dict[str, Any], list[str]]:
    page, errors = _open(browser, page_file, WIDTHS[1])
    try:
        page.wait_for_function(
            "document.querySelector('video').readyState >= 1", timeout=LOAD_TIMEOUT_MS
        )
        info = page.evaluate(_VIDEO_JS)
        page.wait_for_function(
            "document.querySelector('video').currentTime > 0", timeout=LOAD_TIMEOUT_MS
        )
        links = page.evaluate(
            "() => [...document.querySelectorAll('.files a')].map(a => [a.textContent, a.href,"
            " a.parentElement.textContent])"
        )
    finally:
        page.close()
    # the browser resolved each relative href: it must name the file, and show its size
    files = [Path(unquote(urlparse(href).path)) for _, href, _ in links]
    info["links"] = links
    info["links_ok"] = [
        f.is_file() and f"{name} ({fmt_bytes(f.stat().st_size)})" in text
        for f, (name, _, text) in zip(files, links, strict=True)
    ]
    return info, errors


def test_run_video_plays_inline(browser, reports) -> None:
    info, errors = _play(browser, reports["run"])
    assert info["muted"] and info["inline"] and info["controls"]
    assert (info["w"], info["h"]) == VIDEO_SIZE
    assert info["duration"] == pytest.approx(VIDEO_FRAMES / VIDEO_FPS, abs=1.0 / VIDEO_FPS)
    assert info["src"].endswith("/run/" + VIDEO_FILE)
    names = [n for n, _, _ in info["links"]]
    assert names == [VIDEO_FILE, MCAP_FILE, POSTER_FILE]
    assert all(info["links_ok"])
    assert errors == []


def test_report_written_elsewhere_still_finds_the_video(browser, reports) -> None:
    """``aeroroof report RUN -o OTHER/r.html``: the video's relative src points back at RUN."""
    other = reports["root"] / "elsewhere" / "deeper"
    out = write_run_report(reports["run"].parent, other / "r.html")
    info, errors = _play(browser, out)
    assert info["src"].endswith("/run/" + VIDEO_FILE) and all(info["links_ok"])
    assert errors == []


def test_poster_only_run_shows_the_poster(browser, reports, tmp_path: Path) -> None:
    run = tmp_path / "run"
    shutil.copytree(reports["run"].parent, run)
    (run / VIDEO_FILE).unlink()
    page, errors = _open(browser, write_run_report(run), WIDTHS[0])
    try:
        n_video = page.evaluate("document.querySelectorAll('video').length")
        gifs = page.evaluate(
            "[...document.querySelectorAll('img')].filter(i => i.src.startsWith('data:image/gif'))"
            ".map(i => i.complete && i.naturalWidth)"
        )
    finally:
        page.close()
    assert n_video == 0 and gifs == [VIDEO_SIZE[0]]
    assert errors == []
