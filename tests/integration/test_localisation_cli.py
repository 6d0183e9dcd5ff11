"""``--localisation`` on simulate, campaign and fly: bad input is exit 2 and one message."""

from __future__ import annotations

import pytest

from aeroroof.cli import main


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own errors
        code = exc.code if isinstance(exc.code, int) else 2
    return code, capsys.readouterr().err


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--localisation", "foo", "-o", "{out}"],
        ["campaign", "--builtin", "reliability", "--localisation", "foo", "-o", "{out}"],
        ["fly", "--connect", "udpout:127.0.0.1:9", "--localisation", "foo", "-o", "{out}"],
    ],
    ids=["simulate", "campaign", "fly"],
)
def test_unknown_mode_is_refused(argv, tmp_path, capsys) -> None:
    out = tmp_path / "out"
    code, err = _run([a.format(out=out) for a in argv], capsys)
    assert code == 2
    lines = [ln for ln in err.splitlines() if "error:" in ln]
    assert len(lines) == 1 and "--localisation" in lines[0] and "'foo'" in lines[0]
    assert "mocap, vision, both" in lines[0]
    assert "Traceback" not in err
    assert not out.exists()


@pytest.mark.parametrize("mode", ["vision", "both"])
def test_fly_refuses_the_camera_modes_naming_what_is_missing(mode, tmp_path, capsys) -> None:
    out = tmp_path / "out"
    argv = ["fly", "--connect", "udpout:127.0.0.1:9", "--localisation", mode, "-o", str(out)]
    code, err = _run(argv, capsys)
    assert code == 2
    assert "camera frames" in err and f"'{mode}'" in err and "Traceback" not in err
    assert len([ln for ln in err.splitlines() if ln.strip()]) == 1
    assert not out.exists()
