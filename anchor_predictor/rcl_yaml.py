# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
YAML as rcl's parameter parser reads it: the typing of plain values, no aliases.

rcl (rcl_yaml_param_parser) types an untagged plain scalar itself, not by YAML 1.1's
resolver: :func:`plain_value` does the same (``yes``/``on`` booleans, ``08`` the float
8.0, ``1_000`` text); quoted values and ``!!str`` stay text. :func:`load_yaml` reads a
document so, with libyaml's parser where PyYAML has it; ``parameter_files`` applies
rcl's section rule to what it returns.
"""

from __future__ import annotations

import math
import re
import sys

import yaml

# -- values: rcl's typing of plain scalars (rcl_yaml_param_parser, get_value) ----------

_PLAIN = "tag:anchor_predictor,2026:plain"
_STR = "tag:yaml.org,2002:str"
_BOOLS = {**dict.fromkeys("Y y yes Yes YES true True TRUE on On ON".split(), True),
          **dict.fromkeys("N n no No NO false False FALSE off Off OFF".split(), False)}
# strtoll(value, 0) consuming the whole text: decimal, 0x hexadecimal, 0 octal.
_INT = re.compile(r"[+-]?(?:0[xX][0-9a-fA-F]+|0[0-7]*|[1-9][0-9]*)\Z")
# strtod consuming the whole text: decimal and hexadecimal floats, inf, nan.
_FLOAT = re.compile(r"""[+-]?(?:(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?
                    |0[xX](?:[0-9a-fA-F]+\.?[0-9a-fA-F]*|\.[0-9a-fA-F]+)(?:[pP][+-]?[0-9]+)?
                    |inf(?:inity)?|nan(?:\([0-9A-Za-z_]*\))?)\Z""", re.X | re.I)
_YAML_SPECIALS = {".nan": math.nan, ".NaN": math.nan, ".NAN": math.nan}
_YAML_SPECIALS.update({sign + inf: (-math.inf if sign == "-" else math.inf)
                       for sign in ("", "+", "-") for inf in (".inf", ".Inf", ".INF")})


def _float_of(text: str) -> float | None:
    if text in _YAML_SPECIALS:
        return _YAML_SPECIALS[text]
    if not _FLOAT.match(text):
        return None
    body = text.lstrip("+-")
    hexadecimal = body[:2].lower() == "0x"
    if hexadecimal:
        value = float.fromhex(text)
    elif body[:3].lower() == "nan":
        value = math.nan
    else:
        value = float(text)
    if math.isinf(value) and body[:3].lower() != "inf":
        return None                      # strtod overflows (ERANGE): rcl keeps the text
    mantissa = re.split("[pP]" if hexadecimal else "[eE]", body[2:] if hexadecimal
                        else body)[0]
    if 0.0 < abs(value) < sys.float_info.min or (value == 0.0 and mantissa.strip("0.")):
        return None                      # underflows (ERANGE): rcl keeps the text too
    return value


def plain_value(text: str) -> bool | int | float | str:
    """Type a plain (unquoted, untagged) YAML scalar as rcl's parameter parser does."""
    if text in _BOOLS:
        return _BOOLS[text]
    if _INT.match(text):
        body = text.lstrip("+-")
        base = 16 if body[:2] in ("0x", "0X") else 8 if body[:1] == "0" and body != "0" else 10
        value = int(text, base)
        if -2 ** 63 <= value < 2 ** 63:
            return value
    number = _float_of(text)
    return text if number is None else number


class _RclTyping:
    """A SafeLoader's typing as rcl's: mapping keys stay the text written."""

    def resolve(self, kind, value, implicit):
        if kind is yaml.ScalarNode:   # untagged: typed in construct_object
            return _PLAIN
        return super().resolve(kind, value, implicit)

    def construct_object(self, node, deep=False):
        if not isinstance(node, yaml.ScalarNode):
            return super().construct_object(node, deep)
        # rcl reads no tag but !!str (the others type as if absent) and keeps quoted
        # values as text; block scalars (| and >) are typed like plain ones.
        if node.tag == _STR or node.style in ("'", '"'):
            return node.value
        if not node.value:
            raise yaml.constructor.ConstructorError(None, None, "no value",
                                                    node.start_mark)
        return plain_value(node.value)

    def construct_mapping(self, node, deep=False):
        if not isinstance(node, yaml.MappingNode):
            return super().construct_mapping(node, deep)
        mapping = KeyLines()
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                raise yaml.constructor.ConstructorError(
                    None, None, "a key must be a name", key_node.start_mark)
            key, line = key_node.value, key_node.start_mark.line + 1
            if key in mapping.lines:
                # rcl would merge the two (its parser adds values as it meets them), a
                # YAML mapping keeps one of them: refused, so no reader differs.
                raise yaml.constructor.ConstructorError(
                    None, None, f"'{key}' written twice (lines {mapping.lines[key]} and "
                    f"{line}); write it once", key_node.start_mark)
            mapping.lines[key] = line
            mapping[key] = self.construct_object(value_node, deep=deep)
        return mapping


class KeyLines(dict):
    """A mapping read from YAML, with the 1-based line of each key (``lines``)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.lines: dict[str, int] = {}


# A document read here may be written back (anchor-calibrate's --out): dumped as a mapping.
for _name in ("SafeDumper", "Dumper", "CSafeDumper", "CDumper"):
    _dumper = getattr(yaml, _name, None)
    if _dumper is not None:
        _dumper.add_representer(KeyLines, yaml.representer.SafeRepresenter.represent_dict)


class _RclLoader(_RclTyping, yaml.SafeLoader):
    """PyYAML's own parser with rcl's typing: the one whose error marks we report."""


# libyaml's parser, where PyYAML was built with it, reads a file ten times faster; on a
# file it refuses, the pure-Python parser reads it again for the error (its marks differ:
# libyaml puts an unclosed flow sequence on the line after it).
_FAST = None
if getattr(yaml, "__with_libyaml__", False):
    class _FastRclLoader(_RclTyping, yaml.CSafeLoader):
        """libyaml's parser with rcl's typing."""

    _FAST = (yaml.CSafeLoader, _FastRclLoader)
for _typed in (_RclLoader,) + (() if _FAST is None else (_FAST[1],)):
    # types-PyYAML leaves a constructor's node type open; the map tag's is a MappingNode.
    _typed.add_constructor("tag:yaml.org,2002:map",
                           lambda loader, node: loader.construct_mapping(
                               node, deep=True))  # type: ignore[arg-type]


def load_yaml(text: str):
    """Parse the YAML text of a ROS 2 parameter file (rcl's value typing; no aliases)."""
    if _FAST is not None:
        try:
            return _load_with(text, *_FAST)
        except yaml.YAMLError:
            pass
    return _load_with(text, yaml.SafeLoader, _RclLoader)


def _load_with(text: str, plain, typed):
    """Refuse aliases (parsing with ``plain``), then load ``text`` with ``typed``."""
    for event in yaml.parse(text, Loader=plain):
        if isinstance(event, yaml.AliasEvent):
            mark = event.start_mark
            line = "?" if mark is None else mark.line + 1   # (the parsers mark every event)
            raise yaml.YAMLError(f"line {line}: rcl does not take YAML aliases")
    return yaml.load(text, Loader=typed)


def yaml_problem(exc: Exception) -> tuple[int | None, str]:
    """Return the 1-based line (None if unknown) and the problem of a YAML parse error."""
    mark = getattr(exc, "problem_mark", None)
    line = getattr(mark, "line", None)
    return (None if line is None else line + 1), str(getattr(exc, "problem", None) or exc)
