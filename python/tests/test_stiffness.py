"""stiffness(): the tables equal the CLI's files; Table's columns, metadata and pandas view."""

import numpy as np
import pytest

import facegear
from conftest import SEED, SPUR, assert_close, run_cli

# Both sides print shortest round-trip decimals and compute with the same library calls, so
# the numbers should agree to the last bit; 1e-12 leaves room only for the float offset, which
# the CLI forms as mm * 1e-3 (0.1 * 1e-3 = 1.0000000000000002e-4) and Python takes in metres.
RTOL = 1e-12


def compare(py_table, cli_table):
    py_cols, cli_cols = py_table.columns, cli_table.columns
    assert list(py_cols) == list(cli_cols)
    for name in cli_cols:
        assert_close(py_cols[name], cli_cols[name], RTOL, name)
    for key in ("pinion_torque_n_m", "positions", "units"):
        assert py_table.metadata.get(key) == cli_table.metadata.get(key), key


def test_face_gear_analytic_tables_equal_the_clis_files(tmp_path):
    cli = run_cli("stiffness", "--config", SEED, "--method", "analytic", "--positions", 16,
                  "--float-mm", "0,0.1", "--out", tmp_path)
    assert cli.returncode == 0, cli.stderr
    design = facegear.Design.from_toml(SEED)
    tables = facegear.stiffness(design, floats_m=[0.0, 1e-4], method="analytic", positions=16)
    assert len(tables) == 2
    for t, tag in zip(tables, ["0", "0.1"]):
        compare(t, facegear.Table.from_csv(tmp_path / f"k_mesh_float{tag}mm.csv"))
    # The float moves the load: the two tables differ (the comparison is not vacuous).
    assert abs(tables[0].mean_k_mesh_n_per_m() / tables[1].mean_k_mesh_n_per_m() - 1) > 1e-3


def test_spur_analytic_table_equals_the_clis_file(tmp_path):
    # --out is a folder: one table is k_mesh.csv in it.
    out = tmp_path / "spur" / "k_mesh.csv"
    cli = run_cli("stiffness", "--config", SPUR, "--method", "analytic", "--positions", 24,
                  "--out", out.parent)
    assert cli.returncode == 0, cli.stderr
    [t] = facegear.stiffness(facegear.Design.from_toml(SPUR), method="analytic", positions=24)
    compare(t, facegear.Table.from_csv(out))


def test_one_table_per_float_and_torque_in_that_order():
    design = facegear.Design.from_toml(SEED)
    tables = facegear.stiffness(design, floats_m=[0.0, 1e-4], torques_n_m=[200.0, 400.0],
                                method="analytic", positions=8)
    got = [(t.metadata["float_offset_m"], t.metadata["pinion_torque_n_m"]) for t in tables]
    assert got == [(0.0, 200), (0.0, 400), (1e-4, 200), (1e-4, 400)]
    # The face-gear slices start as a point contact that more torque spreads over more slices,
    # so the secant stiffness F/δ rises with the load (fem::reference::analytic::face_gear's doc).
    assert tables[1].mean_k_mesh_n_per_m() > tables[0].mean_k_mesh_n_per_m()
    assert tables[3].mean_k_mesh_n_per_m() > tables[2].mean_k_mesh_n_per_m()


def test_table_columns_metadata_and_round_trip(tmp_path):
    [t] = facegear.stiffness(facegear.Design.from_toml(SPUR), method="analytic", positions=12)
    assert len(t) == 12
    assert isinstance(t.k_mesh_n_per_m, np.ndarray) and t.k_mesh_n_per_m.dtype == np.float64
    assert np.all(np.diff(t.mesh_phase) > 0) and t.mesh_phase[0] == 0.0
    md = t.metadata
    # Typed metadata: whole numbers as int, other numbers as float, the rest as str.
    assert md["positions"] == 12 and isinstance(md["positions"], int)
    assert isinstance(md["source"], str) and "stiffness" in md["source"]
    assert "N/m" in md["units"]
    path = tmp_path / "t.csv"
    t.to_csv(path)
    back = facegear.Table.from_csv(path)
    assert back.to_csv_string() == t.to_csv_string()
    # The mean is that of the periodic piecewise-linear interpolant: for equal steps the
    # trapezoid rule with wrap-around is the plain mean of the samples.
    assert t.mean_k_mesh_n_per_m() == pytest.approx(t.k_mesh_n_per_m.mean(), rel=1e-12)


def test_to_pandas_has_the_columns_and_the_metadata():
    pd = pytest.importorskip("pandas")
    [t] = facegear.stiffness(facegear.Design.from_toml(SPUR), method="analytic", positions=12)
    df = t.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == list(t.columns)
    np.testing.assert_array_equal(df["k_mesh_n_per_m"].to_numpy(), t.k_mesh_n_per_m)
    assert df.attrs["positions"] == 12


@pytest.mark.parametrize(
    "kwargs, key",
    [
        ({"method": "magic"}, "method"),
        ({"positions": 1}, "positions"),
        ({"torques_n_m": [-1.0]}, "torques_n_m"),
        ({"floats_m": [float("nan")]}, "floats_m"),
    ],
)
def test_bad_arguments_raise_with_the_argument_named(kwargs, key):
    with pytest.raises(facegear.DesignError) as e:
        facegear.stiffness(facegear.Design.from_toml(SEED), **{"method": "analytic", **kwargs})
    assert e.value.key == key, str(e.value)


def test_a_spur_pair_has_no_float():
    with pytest.raises(facegear.DesignError, match="spur pair"):
        facegear.stiffness(facegear.Design.from_toml(SPUR), floats_m=[1e-4], method="analytic")


def test_a_modified_design_is_refused_as_by_the_cli():
    relieved = SEED.parent / "seed-helicopter-relieved.toml"
    with pytest.raises(facegear.DesignError) as e:
        facegear.stiffness(facegear.Design.from_toml(relieved), method="analytic")
    assert e.value.key == "modification"


def coarse_spur(tmp_path):
    """The spur validation case on a 5-tooth sector with a coarse mesh (4 122 dofs per body):
    a reduced case that keeps the FE comparison at about a second per side (the full case's
    figures are in the README; this test is about the binding giving the CLI's numbers)."""
    import re

    text = SPUR.read_text().replace('model = "whole"', 'model = "sector"')
    for key, n in [("face_width_elements", 2), ("rim_elements", 3),
                   ("tooth_half_width_elements", 3), ("flank_elements", 5),
                   ("fillet_elements", 2), ("lower_fillet_elements", 2),
                   ("root_land_elements", 2)]:
        text, k = re.subn(rf"^{key} = .*$", f"{key} = {n}", text, flags=re.M)
        assert k == 1, key
    path = tmp_path / "spur-coarse.toml"
    path.write_text(text)
    return path


def test_spur_fe_table_equals_the_clis_file(tmp_path):
    config = coarse_spur(tmp_path)
    out = tmp_path / "fe" / "k_mesh.csv"
    cli = run_cli("stiffness", "--config", config, "--method", "fe", "--positions", 6,
                  "--out", out.parent)
    assert cli.returncode == 0, cli.stderr
    [t] = facegear.stiffness(facegear.Design.from_toml(config), method="fe", positions=6)
    want = facegear.Table.from_csv(out)
    compare(t, want)
    for key in ("method", "element", "mesh_pinion", "mesh_gear", "k_mesh_definition"):
        assert t.metadata[key] == want.metadata[key], key


def test_a_modified_spur_fe_table_equals_the_clis_file(tmp_path):
    # The FE job applies [modification.pinion] to the contact's initial gaps in both callers:
    # a tip relief on the coarse case gives the CLI's table, with a non-zero unloaded TE.
    config = coarse_spur(tmp_path)
    text = config.read_text()
    cut = text.index("[fem]")
    relief = ("[modification.pinion]\ntip_relief_m = 20e-6\n"
              "tip_relief_start_diameter_m = 98.57e-3\n\n")
    config.write_text(text[:cut] + relief + text[cut:])
    out = tmp_path / "fe-relieved"
    cli = run_cli("stiffness", "--config", config, "--method", "fe", "--positions", 6,
                  "--out", out)
    assert cli.returncode == 0, cli.stderr
    [t] = facegear.stiffness(facegear.Design.from_toml(config), method="fe", positions=6)
    compare(t, facegear.Table.from_csv(out / "k_mesh.csv"))
    assert np.max(np.abs(t.columns["unloaded_te_m"])) > 1e-7
