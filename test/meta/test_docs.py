# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
The documentation cannot drift from the code.

Generated tables are current, links resolve, the README stays short, and what the code
cites exists in the repository.
"""

import importlib.util
import re

import pytest

from ..cli_run import run_main
from ..helpers import REPO

DOCS = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]
README_MAX_BYTES = 10500


def _doc_tables():
    spec = importlib.util.spec_from_file_location("doc_tables",
                                                  REPO / "scripts" / "doc_tables.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_generated_tables_are_current():
    tables = _doc_tables()
    stale = [str(p.relative_to(REPO)) for p in tables.stale_files()]
    assert not stale, (f"generated tables out of date in {stale}: run "
                       f"`{tables.REGENERATE}` and commit the result")


def test_every_generated_table_is_in_the_docs():
    tables = _doc_tables()
    text = "".join(p.read_text(encoding="utf-8") for p in DOCS)
    for name in tables.TABLES:
        assert f"<!-- BEGIN generated: {name} -->" in text, name


def test_a_changed_schema_makes_the_check_fail(monkeypatch):
    """Check that the check can fail: a unit changed in the schema changes the rendered table."""
    tables = _doc_tables()
    spec = tables.SCHEMA[0]
    changed = (spec.__class__(spec.name, "g", spec.description, spec.default,
                              spec.minimum, spec.minimum_inclusive, spec.maximum,
                              spec.maximum_inclusive, spec.choices),) + tables.SCHEMA[1:]
    before = tables.parameters()
    monkeypatch.setattr(tables, "SCHEMA", changed)
    assert tables.parameters() != before


LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.name)
def test_relative_links_point_to_existing_files(doc):
    broken = []
    for target in LINK.findall(doc.read_text(encoding="utf-8")):
        if re.match(r"^[a-z]+:", target) or target.startswith("#"):
            continue
        path = (doc.parent / target.split("#")[0]).resolve()
        if not path.exists():
            broken.append(target)
    assert not broken, f"{doc.name}: broken links {broken}"


def test_readme_is_short():
    size = len((REPO / "README.md").read_bytes())
    assert size <= README_MAX_BYTES, (f"README.md is {size} bytes (at most "
                                      f"{README_MAX_BYTES}): move detail into docs/")


def _sources():
    for folder in ("anchor_predictor", "config", "test", "scripts"):
        for path in sorted((REPO / folder).rglob("*")):
            if path.suffix in (".py", ".yaml") and path.name != "test_docs.py":
                yield path


def test_no_citation_points_outside_the_repository():
    bad = []
    for path in (REPO / "anchor_predictor").rglob("*.py"):
        text = path.read_text(encoding="utf-8")
        for pattern in ("../shared", "shared/model", "NOTES.md", "NOTES item"):
            if pattern in text:
                bad.append(f"{path.relative_to(REPO)}: {pattern}")
    assert not bad, bad


def test_every_cited_model_label_exists():
    model = (REPO / "docs" / "model.md").read_text(encoding="utf-8")
    labels = set(re.findall(r"^#+ .*?\b(C\d+)\b", model, re.M))
    headings = {h.strip().lower() for h in re.findall(r"^#+ (.*)$", model, re.M)}
    missing = []
    for path in _sources():
        text = re.sub(r"\s+", " ", path.read_text(encoding="utf-8").replace("#", " "))
        for label in re.findall(r"docs/model\.md,? (C\d+)", text):
            if label not in labels:
                missing.append(f"{path.relative_to(REPO)}: {label}")
        for section in re.findall(r'docs/model\.md,? "([^"]+)"', text):
            if not any(section.lower() in h for h in headings):
                missing.append(f"{path.relative_to(REPO)}: section {section!r}")
    assert labels >= {f"C{n}" for n in range(1, 12)}, sorted(labels)
    assert not missing, missing


def test_input_topics_documented_as_the_node_subscribes():
    """Check that the inputs table of docs/ros_interface.md names the node's subscriptions."""
    helpers = ("monitor.py", "drop_simulator.py", "demo.py")   # not the node
    node_source = "".join(p.read_text(encoding="utf-8")
                          for p in (REPO / "anchor_predictor" / "ros").rglob("*.py")
                          if p.name not in helpers)
    subscribed = set(re.findall(r'create_subscription\(\s*(\w+),\s*"(\w+)"', node_source))
    interface = (REPO / "docs" / "ros_interface.md").read_text(encoding="utf-8")
    rows = set(re.findall(r"^\| `(\w+)` \(in\) \| `\w+/msg/(\w+)` \|", interface, re.M))
    assert rows == {(topic, kind) for kind, topic in subscribed}


def test_readme_example_is_the_real_output():
    """Check that the README's anchor-predict run is what the command prints now."""
    from anchor_predictor.cli import predict as predict_cli
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    block = re.search(r"```console\n\$ anchor-predict (.*?)\n(.*?)```", readme, re.S)
    assert block, "README: no ```console block with an anchor-predict run"
    args, shown = block.group(1).split(), block.group(2)
    run = run_main(predict_cli.main, "anchor-predict", args)   # test_cli runs the script
    assert run.returncode == 0, run.stderr
    assert run.stdout == shown, ("README's anchor-predict output is not what it prints "
                                 "now: paste the new output")


def test_output_table_lists_the_on_demand_topics():
    """
    Check that the generated output table lists the on-demand topics too.

    Every topic of OUTPUTS, BAND_OUTPUTS and PLAN_OUTPUTS with its type: the band and
    plan topics are created outside OUTPUTS.
    """
    from anchor_predictor.tracking import band, outputs, plan
    table = _doc_tables().output_topics()
    for contract in (outputs.OUTPUTS, band.BAND_OUTPUTS, plan.PLAN_OUTPUTS):
        for topic, (kind, _) in contract.items():
            assert f"| `{topic}` | `{kind}` |" in table, topic
