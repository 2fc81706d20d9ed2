"""docs/architecture.md and the README's Layout table name modules and folders that exist, and
every layer folder is described."""

from __future__ import annotations

import re

from import_graph import ROOT
from test_layers import LAYERS

DOC = (ROOT.parent / "docs" / "architecture.md").read_text(encoding="utf-8")
README = (ROOT.parent / "README.md").read_text(encoding="utf-8")


def _layer_rows() -> dict[str, str]:
    rows = {}
    for line in DOC.splitlines():
        match = re.match(r"\| `(\w+)/` \| (.*)", line)
        if match:
            rows[match.group(1)] = match.group(2)
    return rows


def test_every_layer_is_described_and_its_modules_exist():
    rows = _layer_rows()
    assert set(rows) == set(LAYERS) - {"data"}, "docs/architecture.md's table lists every layer folder"
    for layer, text in rows.items():
        described = text.split("|")[0]
        for name in re.findall(r"`([\w/]+\.py)`", described):
            assert list((ROOT / layer).rglob(name.split("/")[-1])), f"{layer}/{name} named in docs/architecture.md"
        for folder in re.findall(r"`(\w+)/`", described):
            assert (ROOT / layer / folder).is_dir(), f"{layer}/{folder}/ named in docs/architecture.md"


def test_the_data_flow_names_real_modules():
    for path in re.findall(r"`((?:core|engine|language|graphics|teaching|workspace|runs|tui|cli)/[\w/]+\.py)`", DOC):
        assert (ROOT / path).is_file(), f"{path} in docs/architecture.md"


def test_the_readme_layout_names_real_folders():
    section = README.split("## Layout", 1)[1].split("\n## ", 1)[0]
    for folder in re.findall(r"`scara_tui/(\w+)/`", section):
        assert (ROOT / folder).is_dir(), f"scara_tui/{folder}/ in the README's Layout"
    named = set(re.findall(r"`scara_tui/(\w+)/`", section))
    assert set(LAYERS) <= named, f"the README's Layout misses {sorted(set(LAYERS) - named)}"
