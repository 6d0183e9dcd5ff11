"""``aeroroof vehicle-script -o DIR`` writes the shipped script and notes; bad DIR is exit 2."""

from __future__ import annotations

from pathlib import Path

import pytest

from aeroroof.cli import main
from aeroroof.vehicle_script.runtime import script_source


def test_writes_the_shipped_files(tmp_path: Path) -> None:
    out = tmp_path / "APM" / "scripts"
    out.parent.mkdir()
    assert main(["vehicle-script", "-o", str(out)]) == 0
    lua = (out / "nail_interlock.lua").read_text(encoding="utf-8")
    assert lua == script_source()
    notes = (out / "INSTALL.md").read_text(encoding="utf-8")
    for needed in ("SCR_ENABLE", "SCR_HEAP_SIZE", "RELAY1_FUNCTION", "NAIL_SW_PIN",
                   "NAIL_EN_TMO", "NAIL_HOLD", "NAIL_GCS_TMO", "MAV_CMD_DO_SET_RELAY"):  # fmt: skip
        assert needed in notes


@pytest.mark.parametrize("bad", ["a_file", "missing/deeper"])
def test_bad_dir_is_exit_2(tmp_path: Path, bad: str, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "a_file").write_text("x")
    assert main(["vehicle-script", "-o", str(tmp_path / bad)]) == 2
    err = capsys.readouterr().err
    assert str(tmp_path / bad) in err and "Traceback" not in err
