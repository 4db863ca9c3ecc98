# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Check that no docstring says its summary twice.

The rule of docs/contributing.md: one summary line, then only what it does not say. A
docstring repeats itself when 80 % or more of the summary's words (counted with their
repetitions) appear again in the first sentence after it, which is what a lint pass left
behind when it added a summary line above an old first sentence. ament_pep257 checks the
form of a docstring, not this.
"""

import ast
import re

import pytest

from ..helpers import REPO

SOURCES = [REPO / "anchor_predictor", REPO / "scripts", REPO / "test"]
SHARE = 0.8
WORD = re.compile(r"[a-z0-9_]+")
SENTENCE = re.compile(r"(.+?[.!?])(\s|$)")
DOCUMENTED = (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)


def words(text: str) -> list[str]:
    """Return the lower-case words of ``text`` (letters, digits, underscores)."""
    return WORD.findall(text.lower())


def repeat_share(doc: str) -> float:
    """
    Return the share of the summary's words found again in the sentence after it.

    The summary is the first paragraph (up to the first blank line), the sentence the
    body up to its first ``.``, ``!`` or ``?`` before a space or the end (the whole body
    if none). 0 for a docstring without a body or with a summary of no words.
    """
    parts = doc.strip().split("\n\n", 1)
    if len(parts) < 2:
        return 0.0
    summary = words(parts[0])
    body = " ".join(parts[1].split())
    match = SENTENCE.match(body)
    following = set(words(match.group(1) if match else body))
    if not summary:
        return 0.0
    return sum(w in following for w in summary) / len(summary)


def repeats(source: str, name: str) -> list[str]:
    """
    List the docstrings of ``source`` that repeat their summary, as ``name:line``.

    Module, class, function and method docstrings, nested ones included; a module's
    line is 1.
    """
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, DOCUMENTED):
            doc = ast.get_docstring(node)
            if doc and repeat_share(doc) >= SHARE:
                summary = doc.strip().splitlines()[0]
                found.append(f"{name}:{getattr(node, 'lineno', 1)} {summary}")
    return found


def python_files():
    """Yield every Python source file of the package, the scripts and the tests."""
    for source in SOURCES:
        yield from sorted(source.rglob("*.py"))


GOOD = '''
def shift(values, offset):
    """
    Return ``values`` moved by ``offset``.

    Both in m; ``values`` is not changed.
    """
'''
REPEATED = '''
def shift(values, offset):
    """
    Return ``values`` moved by ``offset``.

    The values moved by ``offset`` (both in m); ``values`` is not changed.
    """
'''


def test_a_body_that_adds_passes_and_one_that_repeats_fails():
    """Check the rule on a good docstring and on the same one with the summary again."""
    assert repeats(GOOD, "good") == []
    assert repeats(REPEATED, "repeated") == ["repeated:2 Return ``values`` moved by ``offset``."]


@pytest.mark.parametrize("doc, share", [
    ("One line only.", 0.0),
    ("A height (m).\n\nA height (m) above the mudline.", 1.0),
    ("A height above the mudline.\n\nThe height is m. Above the mudline and so on.", 0.4),
    ("Five words in a summary.\n\nFour words in a summary, one not: words", 0.8),
    ("Five words in a summary.\n\nThree words in a line, not the others", 0.6),
])
def test_the_share_counts_the_summary_words_in_the_first_sentence_only(doc, share):
    """Check the share on docstrings counted by hand, at and around the 80 % bound."""
    assert repeat_share(doc) == pytest.approx(share)


def test_every_kind_of_docstring_is_checked():
    """Check that module, class, method, nested and async function docstrings are read."""
    def doc(what, indent):
        return f'"""\n{indent}Say {what}.\n\n{indent}Say {what} again.\n{indent}"""'
    source = (f"{doc('module', '')}\n\n\nclass A:\n    {doc('class', ' ' * 4)}\n\n"
              f"    def m(self):\n        {doc('method', ' ' * 8)}\n\n"
              f"        def inner():\n            {doc('nested', ' ' * 12)}\n\n\n"
              f"async def f():\n    {doc('async', ' ' * 4)}\n")
    found = sorted(hit.split(" ", 1)[1] for hit in repeats(source, "s"))
    assert found == ["Say async.", "Say class.", "Say method.", "Say module.", "Say nested."]


def test_no_docstring_says_its_summary_twice():
    """Check every docstring of the package, the scripts and the tests against the rule."""
    found = [hit for path in python_files()
             for hit in repeats(path.read_text(), str(path.relative_to(REPO)))]
    assert not found, f"{len(found)} docstrings repeat their summary:\n" + "\n".join(found)
