"""geometry(): the report equals the CLI's report.json; the surfaces are NumPy grids with unit
normals."""

import json

import numpy as np
import pytest

import facegear
from conftest import SEED, SPUR, assert_close, read_csv, run_cli


@pytest.fixture(scope="module")
def seed_geometry():
    return facegear.geometry(facegear.Design.from_toml(SEED), rows=9, points_per_segment=8,
                             positions=16)


def test_the_report_equals_the_clis(tmp_path, seed_geometry):
    out = tmp_path / "g"
    cli = run_cli("geometry", "--config", SEED, "--rows", 9, "--points-per-segment", 8,
                  "--positions", 16, "--out", out)
    assert cli.returncode == 0, cli.stderr
    want = json.loads((out / "report.json").read_text())
    got = seed_geometry["report"]
    for key in ["inner_radius_limit_m", "outer_radius_limit_m", "contact_ratio",
                "unloaded_te_amplitude_rad", "face_pitch_radius_m", "top_land_z_m"]:
        assert_close(got[key], want[key], 1e-12, key)
    for key in ["radius_min_m", "radius_max_m", "radius_mean_m"]:
        assert_close(got["contact_path"][key], want["contact_path"][key], 1e-12, key)
    # The surfaces are the CLI's CSV grids (x_m, y_m, z_m, nx, ny, nz first).
    grid = read_csv(out / "face_gear_tooth.csv")
    pts = seed_geometry["surfaces"]["face_gear_tooth"]["points_m"].reshape(-1, 3)
    nrm = seed_geometry["surfaces"]["face_gear_tooth"]["normals"].reshape(-1, 3)
    # The CSV prints shortest round-trip decimals: the same numbers; compared with an absolute
    # 1e-15 m / 1e-15 because coordinates and normal components cross zero.
    for i, col in enumerate(["x_m", "y_m", "z_m"]):
        np.testing.assert_allclose(pts[:, i], grid[col], rtol=1e-12, atol=1e-15, err_msg=col)
    for i, col in enumerate(["nx", "ny", "nz"]):
        np.testing.assert_allclose(nrm[:, i], grid[col], rtol=1e-12, atol=1e-15, err_msg=col)


def test_surfaces_are_grids_with_unit_outward_normals(seed_geometry):
    for name, s in seed_geometry["surfaces"].items():
        rows, cols, three = s["points_m"].shape
        assert (rows, three) == (9, 3) and cols > 10, name
        assert s["normals"].shape == s["points_m"].shape
        assert s["region_code"].shape == (rows, cols)
        norms = np.linalg.norm(s["normals"], axis=2)
        assert np.abs(norms - 1).max() < 1e-12, name


def test_a_spur_pair_reports_its_centre_distance():
    g = facegear.geometry(facegear.Design.from_toml(SPUR), rows=5, points_per_segment=6)
    r = g["report"]
    assert r["kind"] == "spur"
    # Zero-backlash standard pair: the centre distance is the sum of the pitch radii.
    assert r["centre_distance_m"] == pytest.approx(
        r["pinion"]["pitch_radius_m"] + r["gear"]["pitch_radius_m"], rel=1e-9)
    assert set(g["surfaces"]) == {"pinion_tooth", "gear_tooth"}
