"""Shared paths: the repository, its bundled examples and the built CLI binary.

The comparisons run `target/release/facegear` (built by the README's first command and by
`cargo test --release --workspace`, which .ci/run runs before pytest); a missing binary is a
failure with the command to build it, not a skip: these tests exist to compare the two.
"""

import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
SEED = REPO / "examples" / "seed-helicopter.toml"
SPUR = REPO / "examples" / "spur-validation.toml"
CLI = pathlib.Path(os.environ.get("FACEGEAR_CLI", REPO / "target" / "release" / "facegear"))


def run_cli(*args, cwd=REPO):
    """Runs the facegear binary; returns the CompletedProcess (text)."""
    if not CLI.exists():
        pytest.fail(f"{CLI} is missing: build it with `cargo build --release -p facegear-cli`")
    return subprocess.run([str(CLI), *map(str, args)], cwd=cwd, capture_output=True, text=True)


def assert_close(a, b, rtol, what):
    """Element-wise |a - b| <= rtol * max(|a|, |b|), NaN refused on both sides."""
    import numpy as np

    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    assert a.shape == b.shape, f"{what}: shapes {a.shape} and {b.shape}"
    assert np.isfinite(a).all() and np.isfinite(b).all(), f"{what}: a non-finite value"
    scale = np.maximum(np.abs(a), np.abs(b))
    bad = np.abs(a - b) > rtol * scale
    assert not bad.any(), f"{what}: {a[bad][:5]} against {b[bad][:5]} (rtol {rtol})"


def read_csv(path):
    """A CLI CSV file (leading `#` lines, a header, rows) as {column: array}; numeric columns
    as float arrays, the others (region and side names) as str arrays."""
    import numpy as np

    lines = [l for l in pathlib.Path(path).read_text().splitlines() if not l.startswith("#")]
    header = lines[0].split(",")
    cells = [l.split(",") for l in lines[1:] if l]
    out = {}
    for i, name in enumerate(header):
        col = [r[i] for r in cells]
        try:
            out[name] = np.array([float(x) for x in col])
        except ValueError:
            out[name] = np.array(col)
    return out
