"""Design.from_toml / from_dict: the CLI's validation, Python exceptions that name the key."""

import tomllib

import pytest

import facegear
from conftest import SEED, SPUR, run_cli


def seed_dict():
    with open(SEED, "rb") as f:
        return tomllib.load(f)


def test_the_bundled_designs_load_from_a_file_and_from_a_dict():
    d = facegear.Design.from_toml(SEED)
    assert d.kind == "face_gear"
    assert facegear.Design.from_toml(SPUR).kind == "spur"
    # The dict route writes the same keys as TOML: the same design.
    assert facegear.Design.from_dict(seed_dict()).kind == "face_gear"


@pytest.mark.parametrize(
    "section, key, value, expect_key",
    [
        ("pinion", "teeth", 0, "pinion.teeth"),
        ("tooth", "module_m", -0.0025, "tooth.module_m"),
        ("face_gear", "inner_radius_m", 0.150, None),  # below the undercut limit
        ("pinion", "tethe", 25, "pinion.tethe"),  # unknown key
    ],
)
def test_a_bad_value_raises_design_error_naming_the_key(section, key, value, expect_key):
    d = seed_dict()
    d[section][key] = value
    with pytest.raises(facegear.DesignError) as e:
        facegear.Design.from_dict(d)
    msg = str(e.value)
    assert key in msg, msg
    if expect_key is not None:
        assert e.value.key == expect_key, (e.value.key, msg)
    # A DesignError is a FacegearError.
    assert isinstance(e.value, facegear.FacegearError)


def test_the_error_is_the_clis(tmp_path):
    """The same file gives the same message from the CLI and from Python."""
    text = SEED.read_text().replace("teeth = 25", "teeth = 0", 1)
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    with pytest.raises(facegear.DesignError) as e:
        facegear.Design.from_toml(bad)
    cli = run_cli("geometry", "--config", bad, "--out", tmp_path / "g")
    assert cli.returncode != 0
    # The library's message (file, key, value, valid range) is in the CLI's error chain.
    assert str(e.value).split(": ", 1)[1] in cli.stderr, (str(e.value), cli.stderr)


def test_a_missing_dynamics_key_is_refused_when_the_design_is_read():
    # The whole file is validated before any call, as the CLI's reader does: a [dynamics]
    # section without a required key is refused at once, not at the first dynamics call.
    d = seed_dict()
    del d["dynamics"]["pinion_mass_kg"]
    with pytest.raises(facegear.DesignError) as e:
        facegear.Design.from_dict(d)
    assert e.value.key == "dynamics.pinion_mass_kg", str(e.value)
    assert "pinion_mass_kg is missing" in str(e.value)


@pytest.mark.parametrize(
    "section, key, value, expect_key, hint",
    [
        ("misalignement", "float_offset_m", 1e-4, "misalignement", "did you mean [misalignment]?"),
        ("fem", "position", 8, "fem.position", "did you mean `positions`?"),
        ("torque_split", "max_float", 1e-4, "torque_split.max_float", "did you mean `max_float_m`?"),
    ],
)
def test_an_unknown_section_or_key_is_refused_with_the_nearest_name(section, key, value,
                                                                     expect_key, hint):
    # The silent cases: a misspelled section or key of any section is an error.
    d = seed_dict()
    d.setdefault(section, {})[key] = value
    with pytest.raises(facegear.DesignError) as e:
        facegear.Design.from_dict(d)
    assert e.value.key == expect_key, str(e.value)
    assert hint in str(e.value), str(e.value)


def test_values_python_cannot_write_as_toml_are_refused_with_their_key():
    d = seed_dict()
    d["operating"]["pinion_speed_rpm"] = None
    with pytest.raises(facegear.DesignError) as e:
        facegear.Design.from_dict(d)
    assert e.value.key == "operating.pinion_speed_rpm"


def test_a_missing_file_is_a_facegear_error(tmp_path):
    with pytest.raises(facegear.FacegearError, match="cannot read"):
        facegear.Design.from_toml(tmp_path / "nope.toml")
