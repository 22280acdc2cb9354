"""The claims table: what the paper states holds where the paper's rounding says it should,
and where it does not (the 8.5 % on 0..4 deg) the table shows by how much, for every reading."""
import math

import pytest

from sat_tools.verify import paper_claims as pc


@pytest.fixture(scope="module")
def rows():
    return pc.claims()


def _digits(x: float) -> int:
    """Decimals the paper wrote x with (489.5 -> 1, 23.29 -> 2, 4 -> 0)."""
    text = f"{x:g}"
    return len(text.split(".")[1]) if "." in text else 0


def test_every_stated_number_holds_to_the_papers_rounding(rows):
    for c in rows:
        if c.paper == 8.5:
            continue
        if c.paper == 0.0:
            assert abs(c.ours) < 1e-12, c
        else:
            assert round(c.ours, _digits(c.paper)) == c.paper, c


def test_the_8_5_percent_on_0_to_4_deg_is_not_reproduced_by_any_reading(rows):
    over_range = [c for c in rows if c.paper == 8.5 and "on 0..4°" in c.what]
    at_four = [c for c in rows if c.paper == 8.5 and "at 4° only" in c.what]
    assert len(over_range) == len(at_four) == 4
    assert all(c.ours > 13.0 for c in over_range)  # every reading of "up to": well above 8.5 %
    best = min(over_range + at_four, key=lambda c: abs(c.rel_diff))
    assert best in at_four and "closest" in best.remark
    assert best.ours == pytest.approx(8.59, abs=0.01)


def test_the_table_renders_one_row_per_claim(rows):
    text = pc.render(rows)
    lines = text.splitlines()
    assert len(lines) == len(rows) + 2
    assert all(line.count("|") == 8 for line in lines)  # no stray | inside a cell
    assert not any(math.isnan(c.ours) for c in rows)


def test_main_refuses_arguments(capsys):
    assert pc.main(["--x"]) == 2
    assert pc.main([]) == 0
    assert capsys.readouterr().out.startswith("| where |")


def test_the_verification_document_shows_this_table(rows):
    import pathlib

    root = pathlib.Path(__file__).resolve().parents[3]
    doc = (root / "docs" / "verification.md").read_text(encoding="utf-8")
    assert pc.render(rows) in doc
