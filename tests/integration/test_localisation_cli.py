"""``--localisation`` on simulate, campaign, fly and sitl: bad input is exit 2 and one message."""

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
def test_sitl_kinematic_refuses_the_camera_modes(mode, tmp_path, capsys) -> None:
    # The camera renders the MuJoCo world; the point-mass stand-in has none. (fly takes the
    # camera modes now: tests/integration/test_mavlink_sitl_fly_vision.py.)
    argv = ["sitl", "--vehicle", "kinematic", "--localisation", mode,
            "--mavlink", "udpin:127.0.0.1:0", "--duration", "1"]  # fmt: skip
    code, err = _run(argv, capsys)
    assert code == 2
    assert f"--localisation {mode}" in err and "--vehicle sim" in err and "Traceback" not in err
    assert len([ln for ln in err.splitlines() if ln.strip()]) == 1
