# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Small AGS4 files written by python-ags4 itself, and anchor-profile run in process.

Each group is given as ``{heading: (unit, type)}`` and its rows as lists of text in the
order of the headings; ``""`` is an empty cell, as in the real files.
"""

from anchor_predictor.cli.profile import main
from anchor_predictor.parameter_files import parameters_from_yaml_text

PROJ = ({"PROJ_ID": ("", "ID"), "PROJ_NAME": ("", "X")}, [["P1", "fixture"]])


def frame(columns: dict, rows: list):
    """One group as python-ags4 holds it (a DataFrame): HEADING, then UNIT, TYPE, DATA rows."""
    # Imported here: pandas takes about a second, and every xdist worker collects this.
    import pandas as pd
    names = ["HEADING"] + list(columns)
    data = [dict(zip(names, ["UNIT"] + [u for u, _ in columns.values()])),
            dict(zip(names, ["TYPE"] + [t for _, t in columns.values()]))]
    data += [dict(zip(names, ["DATA"] + [str(v) for v in row])) for row in rows]
    return pd.DataFrame(data, columns=names)


def write(path, groups: dict):
    """Write ``{name: (columns, rows)}`` (plus PROJ) as an AGS4 file; return the path."""
    from python_ags4 import AGS4
    tables = {"PROJ": frame(*PROJ)}
    tables.update({name: frame(columns, rows) for name, (columns, rows) in groups.items()})
    AGS4.dataframe_to_AGS4(tables, {}, str(path), warnings=False)
    read, _ = AGS4.AGS4_to_dataframe(str(path))
    assert set(tables) <= set(read)
    return path


def scpt(stress: str = "MN/m2", pwp: str = "kN/m2", extra: dict | None = None) -> dict:
    """SCPT headings: location, test, depth (m), q_c, u2 and q_t in the given units."""
    columns = {"LOCA_ID": ("", "ID"), "SCPG_TESN": ("", "X"), "SCPT_DPTH": ("m", "2DP"),
               "SCPT_RES": (stress, "3DP"), "SCPT_PWP2": (pwp, "1DP"),
               "SCPT_QT": (stress, "3DP")}
    columns.update(extra or {})
    return columns


def scpg(rows: list) -> tuple:
    """SCPG with the cone area ratio of each (location, test)."""
    return ({"LOCA_ID": ("", "ID"), "SCPG_TESN": ("", "X"), "SCPG_CAR": ("", "2DP")}, rows)


def run(capsys, *args):
    """(exit status, stdout, stderr) of anchor-profile called in this process."""
    try:
        code = main([str(a) for a in args])
    except SystemExit as exc:  # argparse's refusals
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def arrays(text: str) -> dict:
    """Read the soil.profile_* arrays of a fragment with the schema's own YAML reader."""
    return dict(parameters_from_yaml_text(text))


def header(text: str) -> str:
    """Join the fragment's comment lines into one string (wrapping does not matter)."""
    return " ".join(line.lstrip("# ").strip() for line in text.splitlines()
                    if line.startswith("#"))
