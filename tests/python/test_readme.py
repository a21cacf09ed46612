"""README.md's Python snippets run as they are shown (each checks its own results)."""

import contextlib
import io
import os
import re

import pytest

README = os.environ.get("KSPIN_README", os.path.join(os.path.dirname(__file__), "..", "..", "README.md"))
SNIPPETS = ["python-tnco", "python-maxcut", "python-rl"]


def snippet(name):
    with open(README, encoding="utf-8") as file:
        text = file.read()
    found = re.search(f"<!-- snippet:{name}:begin -->\n```python\n(.*?)```\n<!-- snippet:{name}:end -->", text, re.S)
    assert found, f"README.md lacks the snippet {name}"
    return found.group(1)


@pytest.mark.parametrize("name", SNIPPETS)
def test_the_snippet_runs(name):
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        exec(compile(snippet(name), f"README.md:{name}", "exec"), {"__name__": name})
    assert printed.getvalue()
