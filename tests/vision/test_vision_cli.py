"""``aeroroof dataset`` and ``aeroroof detect``: labels that match the image, bad input."""

import json

import pytest

from aeroroof.cli import main


def test_dataset_writes_labelled_renders_and_detect_reads_them(tmp_path, capsys):
    pytest.importorskip("mujoco")
    out = tmp_path / "ds"
    assert main(["dataset", "-o", str(out), "--count", "2", "--binning", "4", "--seed", "5"]) == 0
    lab = json.loads((out / "000000.json").read_text())
    assert lab["camera"]["width_px"] == 320 and len(lab["corners_px"]["uv"]) == 4
    assert len(lab["cutouts_px"]) == 2 and len(lab["corners_px"]["inside"]) == 4
    assert 0.5 <= lab["distance_m"] <= 1.5  # (a corner may be outside the image)
    from aeroroof.vision.camera import CameraConfig

    c = CameraConfig()  # the AEC's setting within the module's bounds
    assert c.exposure_s <= lab["camera"]["exposure_s"] <= c.aec_max_exposure_s
    assert 1.0 <= lab["camera"]["gain"] <= c.aec_max_gain
    assert json.loads((out / "index.json").read_text())["samples"] == ["000000", "000001"]
    left = [n for n in lab["neighbours"] if n["course"] == 0 and n["offset"] == -1]
    assert len(left) == 1  # the laid neighbour on the left: its butt-right corner is beside
    gap = lab["scene"]["joint_gap_m"]  # the target's butt-left corner, a joint gap away
    assert left[0]["origin_R_m"][1] == pytest.approx(lab["shingle_origin_R_m"][1] - 0.9144 - gap)
    d_px = abs(left[0]["corners_px"]["uv"][1][0] - lab["corners_px"]["uv"][0][0])
    assert d_px < 2.0  # 4 mm at 0.5 m is 1.2 px of the 320-px camera (f = 150 px)
    assert any(n["course"] == 1 for n in lab["neighbours"])
    drawn = tmp_path / "det.png"
    assert main(["detect", str(out / "000000.png"), "-o", str(drawn)]) == 0
    assert drawn.stat().st_size > 0
    assert "aeroroof detect:" in capsys.readouterr().out


def test_detect_refuses_bad_input_with_exit_2(tmp_path, capsys):
    bad = tmp_path / "x.png"
    bad.write_text("not an image")
    assert main(["detect", str(bad)]) == 2
    assert main(["detect", str(tmp_path / "missing.png")]) == 2
    err = capsys.readouterr()
    assert "not a readable 8-bit image" in err.out + err.err


def test_detect_takes_a_photograph_of_another_size(tmp_path, capsys):
    cv2 = pytest.importorskip("cv2")
    import numpy as np

    photo = tmp_path / "p.jpg"
    cv2.imwrite(str(photo), np.full((300, 500, 3), 128, np.uint8))
    assert main(["detect", str(photo), "--hfov-deg", "70"]) == 0
    out = capsys.readouterr().out
    assert "pinhole of 70 deg" in out and "no fix" in out


def test_detect_without_opencv_says_what_to_install(tmp_path, monkeypatch, capsys):
    import sys

    img = tmp_path / "x.png"
    img.write_bytes(b"")
    monkeypatch.setitem(sys.modules, "cv2", None)  # as if not installed
    assert main(["detect", str(img)]) == 2
    err = capsys.readouterr()
    assert "aeroroof[vision]" in err.out + err.err
