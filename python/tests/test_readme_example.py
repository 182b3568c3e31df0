"""The README's Python example runs as written (from the repository root) and prints one line
per float."""

import re
import subprocess
import sys

from conftest import REPO


def readme_example():
    text = (REPO / "README.md").read_text()
    section = text.split("\n## Python", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert blocks, "no ```python block in the README's Python section"
    return blocks[0]


def test_the_readme_example_runs_as_written():
    code = readme_example()
    assert len(code.strip().splitlines()) <= 14, "the example is meant to stay about a dozen lines"
    p = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.strip().splitlines()
    assert len(lines) == 3 and all(line.startswith("float ") for line in lines), p.stdout
