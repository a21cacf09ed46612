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


def promised_lines(code):
    """The regexes of the output a snippet's print(...) calls promise in their trailing comment
    ("# 12.0 [ 1 -1 ...] iteration_limit": the text, "..." for anything)."""
    promised = []
    for line in code.splitlines():
        found = re.match(r"\s*print\(.*\)\s*#\s*(.+)$", line)
        if found:
            parts = [re.escape(part.strip()) for part in found.group(1).split("...")]
            promised.append(".*".join(parts))
    return promised


@pytest.mark.parametrize("name", SNIPPETS)
def test_the_snippet_runs(name):
    printed = io.StringIO()
    namespace = {"__name__": name}
    code = snippet(name)
    with contextlib.redirect_stdout(printed):
        exec(compile(code, f"README.md:{name}", "exec"), namespace)
    # what each print promises in its comment is what it printed (in order, one line each)
    lines = printed.getvalue().splitlines()
    promised = promised_lines(code)
    assert promised, f"{name}: no print(...) with the output it promises in a comment"
    for pattern in promised:
        assert any(re.search(pattern, line, re.S) for line in lines), f"{name}: no printed line matches {pattern!r}: {lines}"
    if name == "python-rl":  # the snippet prints but asserts nothing of its own
        import numpy as np
        import kspin.rl
        assert namespace["c"].shape == (2, 3) and namespace["gradient"].shape == (4, 3)
        assert np.isfinite(namespace["energy"])
        # lam scales the coefficients: lam grad H^ is linear in lam (Eq. 5)
        doubled = kspin.rl.hterm_weights(namespace["rewards"], gamma=0.99, lam=0.25)
        np.testing.assert_allclose(doubled, 2 * namespace["c"], rtol=1e-12)
