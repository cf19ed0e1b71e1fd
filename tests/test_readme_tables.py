"""experiments/readme_tables.py: it rewrites only its marked blocks, and the committed READMEs hold what
it writes from the committed stores (a store regenerated without its README fails here)."""

import sys

import pytest

from tests.scripts import load_script


@pytest.fixture(scope="module")
def tables():
    return load_script("readme_tables.py", "readme_tables")


def test_rewrite_replaces_only_its_block(tables):
    text = "intro 1.5\n<!-- t:begin -->\nold 2\n<!-- t:end -->\noutro\n<!-- u:begin -->\nkeep\n<!-- u:end -->\n"
    out = tables.rewrite(text, "t", ["new | 3"])
    assert (
        out == "intro 1.5\n<!-- t:begin -->\nnew | 3\n<!-- t:end -->\noutro\n<!-- u:begin -->\nkeep\n<!-- u:end -->\n"
    )
    with pytest.raises(SystemExit, match="no <!-- v:begin -->"):
        tables.rewrite(text, "v", ["x"])


def test_formatting_of_cells(tables):
    assert tables.ci({"mean": 0.8814, "ci_low": 0.6645, "ci_high": float("inf"), "n": 5}) == "0.881 [0.664, ∞]"
    assert tables.ci({"value": 2.0, "low": 1.0, "high": 3.0, "n": 2}) == "2 [1, 3] (n=2)"
    assert tables.ci({"mean": float("nan"), "ci_low": None, "ci_high": None, "n": 0}) == "–"
    a, b, c = ({"ci_low": lo, "ci_high": hi} for lo, hi in ((0.0, 1.0), (0.5, 2.0), (1.5, 3.0)))
    assert tables.overlap(a, b) == "CIs overlap" and tables.overlap(a, c) == "CIs disjoint"


def test_committed_readmes_are_current(tables, monkeypatch):
    monkeypatch.setattr(sys, "argv", ["readme_tables.py", "--check"])
    tables.main()  # exits 1 naming the stale README
