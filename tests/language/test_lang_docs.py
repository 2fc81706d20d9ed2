"""The language reference's examples compile: every ```prg block of docs/language.md runs, in
order, on one interpreter (as if typed at the command line) with the example workspace."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from scara_tui.engine import load_robot
from scara_tui.language.interpreter import Interpreter
from scara_tui.language.parser import parse
from scara_tui.language.tokens import STATEMENTS

ROOT = Path(__file__).resolve().parents[2]
DOC = (ROOT / "docs" / "language.md").read_text(encoding="utf-8")
BLOCKS = re.findall(r"```prg\n(.*?)```", DOC, flags=re.S)


def test_every_statement_has_a_section_with_an_example():
    sections = re.split(r"\n### ", DOC)
    documented = set()
    for section in sections[1:]:
        title, _, body = section.partition("\n")
        if "```prg" in body or "```text" in body:
            documented.update(word for word in re.findall(r"[A-Z]+", title))
    missing = set(STATEMENTS) - documented - {"NEXT"}
    assert not missing


def test_every_statement_keyword_appears_in_some_prg_example():
    used = {tok.upper() for block in BLOCKS for tok in re.findall(r"[A-Za-z]+", block)}
    assert set(STATEMENTS) - {"POINTS"} <= used


def test_the_examples_run_in_order():
    assert len(BLOCKS) >= 15
    interp = Interpreter(load_robot(), folder=ROOT / "programs")
    for block in BLOCKS:
        parse(block, "docs/language.md")
        interp.execute_line(block, "docs/language.md")


@pytest.mark.parametrize("block", re.findall(r"```text\n(.*?)```", DOC, flags=re.S)[:1])
def test_the_points_statement_example_parses(block):
    parse(block, "docs/language.md")


def test_the_documented_expression_bounds_are_the_parsers():
    from scara_tui.language.parser import MAX_EXPRESSION_DEPTH, MAX_EXPRESSION_OPERANDS

    assert f"at most {MAX_EXPRESSION_OPERANDS} operands" in DOC
    assert f"at most {MAX_EXPRESSION_DEPTH} deep" in " ".join(DOC.split())
