"""The config files read like documentation: every parameter has a why beside its default on
a short line, and design references point at sections of docs/architecture.md that exist."""
import glob
import os
import re

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
FILES = sorted(glob.glob(os.path.join(ROOT, "config", "*.yaml")) +
               glob.glob(os.path.join(ROOT, "config", "navigation", "*.yaml")))
MAX_LINE = 100          # characters: a config line reads without scrolling
MIN_WORDS = 2           # a unit alone ("# m") is no why
KEY = re.compile(r"^\s*(- )?([A-Za-z_]\w*):(.*)$")


def comment_of(rest: str) -> str:
    """The comment after a YAML value; flow values ({...}, [...]) and quoted ones may hold '#'."""
    rest = rest.strip()
    if rest and rest[0] in "{[\"'":
        closer = {"{": "}", "[": "]", '"': '"', "'": "'"}[rest[0]]
        rest = rest[rest.rfind(closer) + 1:]
    return rest.split("#", 1)[1] if "#" in rest else ""


def undocumented(path):
    for n, line in enumerate(open(path, encoding="utf-8"), 1):
        m = KEY.match(line)
        if m and not line.lstrip().startswith("#"):
            words = re.findall(r"[A-Za-z]{2,}", comment_of(m.group(3)))
            if len(words) < MIN_WORDS:
                yield n, line.rstrip()


@pytest.mark.parametrize("path", FILES, ids=lambda p: os.path.relpath(p, ROOT))
def test_every_parameter_has_a_why_on_a_short_line(path):
    lines = open(path, encoding="utf-8").read().splitlines()
    assert max(len(line) for line in lines) <= MAX_LINE, \
        [(n, len(line)) for n, line in enumerate(lines, 1) if len(line) > MAX_LINE]
    assert list(undocumented(path)) == []


@pytest.mark.parametrize("path", FILES, ids=lambda p: os.path.relpath(p, ROOT))
def test_design_references_point_at_docs_architecture(path):
    text = open(path, encoding="utf-8").read()
    assert not re.search(r"DESIGN §|\bissue \d+", text)
    sections = set(re.findall(r"^## (\d+)\.", open(os.path.join(ROOT, "docs", "architecture.md")).read(), re.M))
    for refs in re.findall(r"docs/architecture\.md ((?:§\d+(?:, )?)+)", text):
        assert set(re.findall(r"§(\d+)", refs)) <= sections, refs


def test_a_unit_alone_is_not_a_why():
    assert comment_of(" 0.1   # m") == " m" and len(re.findall(r"[A-Za-z]{2,}", " m")) < MIN_WORDS
    assert comment_of(' {a: "#x"}  # the mux inputs') == " the mux inputs"
