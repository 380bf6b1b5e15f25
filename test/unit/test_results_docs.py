"""docs/results/ and the README's figures: every table is a tool's output, never typed by hand.

Each results file names the commit and the machine it was measured on; each table in the
README's "Latest figures" is a verbatim copy of a table in docs/results/.
"""
import glob
import os
import re

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
RESULTS = sorted(glob.glob(os.path.join(ROOT, "docs", "results", "*.md")))


def tables(text: str) -> list:
    out, cur = [], []
    for line in text.splitlines() + [""]:
        if line.startswith("|"):
            cur.append(line)
        elif cur:
            out.append("\n".join(cur))
            cur = []
    return out


@pytest.mark.parametrize("path", RESULTS, ids=os.path.basename)
def test_a_results_file_names_its_commit_and_machine(path):
    text = open(path, encoding="utf-8").read()
    assert re.search(r"commit:? [0-9a-f]{7}", text), f"{path}: no commit"
    assert re.search(r"\d+ cores", text), f"{path}: no machine"
    assert tables(text), f"{path}: no table"


def test_the_readme_figures_are_copied_from_docs_results():
    readme = open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    figures = readme.split("## Latest figures", 1)[1].split("\n## ", 1)[0]
    published = {t for path in RESULTS for t in tables(open(path, encoding="utf-8").read())}
    copied = tables(figures)
    assert copied, "the README shows no figures"
    for table in copied:
        assert table in published, f"README table not found in docs/results/:\n{table}"
