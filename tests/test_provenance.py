"""Result files: atomic, reproducible byte for byte, with a provenance sidecar."""

import hashlib
import json

import numpy as np
import pytest

from panelflutter import __version__
from panelflutter.provenance import provenance, sidecar_path, write_result, write_sidecar


def test_write_result_reproducible(tmp_path):
    result = {"x": np.array([1.0, np.nan]), "n": np.int64(3), "z": (1, 2)}
    inputs = {"elements": 4, "bc": "ss"}
    write_result(tmp_path / "a.json", result, "boundary", inputs)
    write_result(tmp_path / "b.json", result, "boundary", inputs)
    a = (tmp_path / "a.json").read_bytes()
    assert a == (tmp_path / "b.json").read_bytes()
    data = json.loads(a)
    assert data == {"provenance": provenance("boundary", inputs),
                    "result": {"x": [1.0, None], "n": 3, "z": [1, 2]}}
    assert data["provenance"]["version"] == __version__
    side = json.loads(sidecar_path(tmp_path / "a.json").read_text())
    assert side["sha256"] == hashlib.sha256(a).hexdigest() and side["file"] == "a.json"
    assert {"python", "numpy", "scipy", "platform"} <= side["environment"].keys()


def test_unwritable_folder_is_a_clear_error(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        write_result(tmp_path / "no" / "a.json", {}, "run", {})


def test_sidecar_for_any_file(tmp_path):
    f = tmp_path / "fig.png"
    f.write_bytes(b"\x89PNG")
    side = write_sidecar(f, "sweep", {"points": 3})
    assert side.name == "fig.png.provenance.json"
    assert json.loads(side.read_text())["sha256"] == hashlib.sha256(b"\x89PNG").hexdigest()


def test_npz_is_reproducible(tmp_path):
    from panelflutter.io import write_npz

    a = {"t": np.linspace(0, 1, 5), "shapes": np.eye(3)}
    write_npz(tmp_path / "a.npz", **a)
    write_npz(tmp_path / "b.npz", **a)
    assert (tmp_path / "a.npz").read_bytes() == (tmp_path / "b.npz").read_bytes()
    with np.load(tmp_path / "a.npz") as f:
        assert np.array_equal(f["shapes"], np.eye(3)) and np.array_equal(f["t"], a["t"])


def test_study_dataset_and_sidecar_carry_the_provenance(capsys, tmp_path):
    import xarray as xr

    from panelflutter.cli import main

    f = tmp_path / "s.toml"
    f.write_text("[grid]\nelements = [3]\nbc = ['ss', 'cc']\n")
    assert main(["study", str(f), "--no-progress", "--out", str(tmp_path / "s.nc")]) == 0
    capsys.readouterr()
    with xr.open_dataset(tmp_path / "s.nc", engine="h5netcdf") as ds:
        assert ds.attrs["version"] == __version__ and "study" in ds.attrs
    assert main(["study", str(f), "--no-progress", "--out", str(tmp_path / "t.nc")]) == 0
    capsys.readouterr()
    assert (tmp_path / "s.nc").read_bytes() == (tmp_path / "t.nc").read_bytes()
    side = json.loads((tmp_path / "s.nc.provenance.json").read_text())
    assert side["command"] == "study" and side["input"]["axes"]["bc"] == ["ss", "cc"]
    assert side["sha256"] == hashlib.sha256((tmp_path / "s.nc").read_bytes()).hexdigest()
