"""docs/python.md's worked example runs as written."""

import pathlib
import re

DOC = pathlib.Path(__file__).resolve().parents[3] / "docs" / "python.md"


def test_the_worked_example_runs():
    text = DOC.read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks, "docs/python.md has a python block"
    for block in blocks:
        exec(compile(block, str(DOC), "exec"), {})
