"""Report pieces for the browser: figure size rule, PNG width, table box, replay section."""

from __future__ import annotations

import base64
import re
from pathlib import Path

import matplotlib.pyplot as plt
import pytest

from aeroroof.analysis import report_replay
from aeroroof.analysis.figures import FIG_DPI, save_figure, shown_font_px
from aeroroof.analysis.html import fmt_bytes, html_image, html_table, png_shown_width
from aeroroof.analysis.report_replay import MCAP_FILE, POSTER_FILE, VIDEO_FILE, replay_section

GIF_1PX = base64.b64decode("R0lGODlhAQABAIAAAAAAAP///yH5BAEAAAAALAAAAAABAAEAAAIBRAA7")


@pytest.mark.parametrize(("width_in", "dpi"), [(10.0, 150), (4.0, 100), (6.5, 72)])
def test_png_is_shown_at_its_physical_width(tmp_path: Path, width_in: float, dpi: int) -> None:
    fig = plt.figure(figsize=(width_in, 2.0))
    fig.savefig(tmp_path / "f.png", dpi=dpi)
    plt.close(fig)
    data = (tmp_path / "f.png").read_bytes()
    assert png_shown_width(data) == round(width_in * 96)  # CSS: 96 px per inch, any DPI
    assert f'width="{round(width_in * 96)}"' in html_image(data, "f")
    assert png_shown_width(GIF_1PX) is None and "width=" not in html_image(GIF_1PX, "g")
    assert "data:image/gif;base64," in html_image(GIF_1PX, "g")


def test_smallest_text_as_shown_at_laptop_width(tmp_path: Path) -> None:
    fig, ax = plt.subplots(figsize=(10.0, 3.0))
    ax.set_title("title", fontsize=12)
    ax.tick_params(labelsize=8)
    # 8 pt ticks in a 10 in figure shown 950 CSS px wide: 8 * 950 / (72 * 10) px
    assert save_figure(fig, tmp_path / "a.png") == pytest.approx(8 * 950 / 720)
    small, ax2 = plt.subplots(figsize=(4.0, 3.0))
    ax2.tick_params(labelsize=9)
    small.canvas.draw()
    # 4 in is 384 px at its physical size, narrower than the page: 9 pt = 12 CSS px
    assert shown_font_px(small, 950) == pytest.approx(12.0)
    plt.close(small)
    assert (tmp_path / "a.png").read_bytes()[16:20] == (10 * FIG_DPI).to_bytes(4, "big")


def test_table_sits_in_its_own_scroll_box() -> None:
    t = html_table([{"e_h_median": 1.0}], caption="c")
    assert t.startswith('<div class="tw"><table>') and t.endswith("</table></div>")
    assert "<thead><tr><th>e_h_median</th></tr></thead><tbody>" in t


def _files(d: Path, names: dict[str, bytes]) -> Path:
    d.mkdir(parents=True, exist_ok=True)
    for name, data in names.items():
        (d / name).write_bytes(data)
    return d


def test_replay_section_video_poster_and_links(tmp_path: Path) -> None:
    assert replay_section(_files(tmp_path / "empty", {}), tmp_path / "empty") is None
    run = _files(tmp_path / "run", {VIDEO_FILE: b"v" * 2500, POSTER_FILE: GIF_1PX,
                                    MCAP_FILE: b"m" * 1_234_567})  # fmt: skip
    html = replay_section(run, run)
    assert html is not None
    video = re.search(r"<video [^>]*>", html)
    assert video is not None
    for attr in ("controls", "muted", "playsinline", 'preload="metadata"',
                 f'poster="{POSTER_FILE}"'):  # fmt: skip
        assert attr in video.group(0)
    assert f'<source src="{VIDEO_FILE}" type="video/mp4">' in html
    assert "data:image/gif;base64," + base64.b64encode(GIF_1PX).decode() in html
    assert f'<a href="{VIDEO_FILE}">{VIDEO_FILE}</a> (2.5 kB)' in html
    assert f'<a href="{MCAP_FILE}">{MCAP_FILE}</a> (1.23 MB)' in html
    assert f'<a href="{POSTER_FILE}">{POSTER_FILE}</a> (42 B)' in html and len(GIF_1PX) == 42
    assert fmt_bytes(999) == "999 B" and fmt_bytes(1000) == "1.0 kB"
    # a report written into another folder points back at the run
    html2 = replay_section(run, tmp_path / "out" / "sub")
    assert html2 is not None and f'src="../../run/{VIDEO_FILE}"' in html2


def test_replay_section_poster_only_and_too_large(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    run = _files(tmp_path / "run", {POSTER_FILE: GIF_1PX})
    html = replay_section(run, run)
    assert html is not None and "<video" not in html and "data:image/gif" in html
    monkeypatch.setattr(report_replay, "POSTER_EMBED_MAX_BYTES", len(GIF_1PX) - 1)
    html = replay_section(run, run)
    assert html is not None and "data:image/gif" not in html and "too large to embed" in html
    assert f'<a href="{POSTER_FILE}">' in html
