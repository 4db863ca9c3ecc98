# Copyright 2026 anchor_predictor developers
# SPDX-License-Identifier: Apache-2.0
"""
Section forms of ROS 2 parameter files and what a node receives from each (no rclpy).

Each form: the files (YAML texts, given in this order), the node's full name and the
flat parameters it receives, or REFUSED where rcl refuses the file. The values were
written from rcl's and rclpy's rules (parameter_files' docstring); the ROS test
(ros/test_parameter_files_rcl.py) checks each one against a real rclpy node.
"""

import math

REFUSED = "refused"
ROOT = "/anchor_predictor"
IN_NS = "/ns/anchor_predictor"
DEEP = "/a/b/anchor_predictor"


def section(name: str, body: str = "{x: 1}") -> str:
    """Return one section ``name: {ros__parameters: body}`` as YAML text."""
    return f"{name}:\n  ros__parameters: {body}\n"


# id: (files, full name, parameters received)
FORMS = {
    "/** at the root": ([section("/**")], ROOT, {"x": 1}),
    "/** in a namespace": ([section("/**")], DEEP, {"x": 1}),
    "'**' quoted (rcl makes it /**)": ([section('"**"')], IN_NS, {"x": 1}),
    "/* at the root": ([section("/*")], ROOT, {"x": 1}),
    "/* is one name: not in a namespace": ([section("/*")], IN_NS, {}),
    "'*' quoted (rcl makes it /*)": ([section('"*"')], ROOT, {"x": 1}),
    "relative node name": ([section("anchor_predictor")], ROOT, {"x": 1}),
    "relative name is absolute from /": ([section("anchor_predictor")], IN_NS, {}),
    "absolute node name": ([section("/anchor_predictor")], ROOT, {"x": 1}),
    "/**/name at the root": ([section("/**/anchor_predictor")], ROOT, {"x": 1}),
    "/**/name two namespaces down": ([section("/**/anchor_predictor")], DEEP, {"x": 1}),
    "/**/name of another node": ([section("/**/other_node")], DEEP, {}),
    "/*/name needs one namespace": ([section("/*/anchor_predictor")], ROOT, {}),
    "/*/name in one namespace": ([section("/*/anchor_predictor")], IN_NS, {"x": 1}),
    "/*/name not in two": ([section("/*/anchor_predictor")], DEEP, {}),
    "ns/*": ([section("ns/*")], IN_NS, {"x": 1}),
    "/ns/*": ([section("/ns/*")], IN_NS, {"x": 1}),
    "/ns/* not at the root": ([section("/ns/*")], ROOT, {}),
    "/ns/**": ([section("/ns/**")], IN_NS, {"x": 1}),
    "/a/**": ([section("/a/**")], DEEP, {"x": 1}),
    "full name in a namespace": ([section("/ns/anchor_predictor")], IN_NS, {"x": 1}),
    "other namespace": ([section("/other/anchor_predictor")], IN_NS, {}),
    "nested namespace": (["ns:\n  anchor_predictor:\n    ros__parameters: {x: 1}\n"],
                         IN_NS, {"x": 1}),
    "nested under /**": (["/**:\n  anchor_predictor:\n    ros__parameters: {x: 1}\n"],
                         DEEP, {"x": 1}),
    "nested siblings": (["ns:\n  anchor_predictor:\n    ros__parameters: {x: 1}\n"
                         "  other:\n    ros__parameters: {y: 2}\n"], IN_NS, {"x": 1}),
    "another node only": ([section("other_node")], ROOT, {}),
    "later section wins (/** last)": ([section("anchor_predictor", "{x: 1, y: 1}")
                                       + section("/**", "{x: 2}")], ROOT,
                                      {"x": 2, "y": 1}),
    "later section wins (node last)": ([section("/**", "{x: 2, y: 2}")
                                        + section("anchor_predictor", "{x: 1}")], ROOT,
                                       {"x": 1, "y": 2}),
    "relative and absolute name both apply, in order": (
        [section("/anchor_predictor", "{x: 1}") + section("anchor_predictor", "{x: 2}")],
        ROOT, {"x": 2}),
    "three wildcards in order": (
        [section("/ns/*", "{x: 1}") + section("/**/anchor_predictor", "{x: 2, y: 2}")
         + section("/**", "{y: 3, z: 3}")], IN_NS, {"x": 2, "y": 3, "z": 3}),
    # Several files: one list of sections in order of first appearance; a name seen
    # again in a later file updates its first place.
    "second file replaces a value": (
        [section("/**", "{x: 1, y: 1}"), section("/**", "{x: 2}")], ROOT,
        {"x": 2, "y": 1}),
    "a later file's /** keeps its first place": (
        [section("/**", "{x: 1}") + section("anchor_predictor", "{x: 2}"),
         section("/**", "{x: 3}")], ROOT, {"x": 2}),
    "a later file's new section applies last": (
        [section("anchor_predictor", "{x: 1}"), section("/**", "{x: 3}")], ROOT,
        {"x": 3}),
    "nested parameters": ([section("/**", "{anchor: {mass: 5.0, shape: {r: 1}}}")], ROOT,
                          {"anchor.mass": 5.0, "anchor.shape.r": 1}),
    "a key starting ros__parameters counts": ([section("/**").replace(
        "ros__parameters", "ros__parameters_x")], ROOT, {"x": 1}),
    "empty ros__parameters": ([section("/**", "{}")], ROOT, {}),
    "typed values": ([section("/**", "{a: y, b: Off, c: 1e5, d: inf, e: 08, f: 0x1F, "
                              "g: 1_000, h: '1.5', i: 1e999, j: -.inf, k: 1., l: text, "
                              "m: [1.0, 2.5], n: [y, no], o: 017}")], ROOT,
                     {"a": True, "b": False, "c": 1e5, "d": math.inf, "e": 8.0, "f": 31,
                      "g": "1_000", "h": "1.5", "i": "1e999", "j": -math.inf, "k": 1.0,
                      "l": "text", "m": [1.0, 2.5], "n": [True, False], "o": 15}),
    "tags: rcl reads !!str only": (
        [section("/**", "{x: !!float 1, y: !!str 1, z: !!int '1'}")], ROOT,
        {"x": 1, "y": "1", "z": "1"}),
    "block scalars are typed, quoted ones text": (
        ["/**:\n  ros__parameters:\n    x: >-\n      5\n    y: |-\n      1.5\n"
         "    z: |\n      7\n    q: '5'\n"], ROOT, {"x": 5, "y": 1.5, "z": "7\n", "q": "5"}),
    "strtod's range: text outside it": (
        [section("/**", "{y: 1e-310, z: 1e-400, w: 2.2250738585072014e-308}")], ROOT,
        {"y": "1e-310", "z": "1e-400", "w": 2.2250738585072014e-308}),
    # Refused by rcl (and so by every tool and the node's start-up check).
    "a parameter without a value": ([section("/**", "{x: , y: 1}")], ROOT, REFUSED),
    "ros__parameters without a value": (["/**:\n  ros__parameters:\n"], ROOT, REFUSED),
    "invalid node name": ([section("anchor_*")], ROOT, REFUSED),
    "node name starting with a digit": ([section("1node")], ROOT, REFUSED),
    "repeated slash": ([section("/ns//anchor_predictor")], IN_NS, REFUSED),
    "invalid namespace part": ([section("/n-s/anchor_predictor")], IN_NS, REFUSED),
    "a key after ros__parameters": (
        ["anchor_predictor:\n  ros__parameters: {x: 1}\n  sub:\n"
         "    ros__parameters: {y: 2}\n"], ROOT, REFUSED),
    "a value above ros__parameters": (["anchor_predictor:\n  x: 1\n"], ROOT, REFUSED),
    "ros__parameters without a node name": (["ros__parameters: {x: 1}\n"], ROOT,
                                            REFUSED),
    "a list mixing int and float": ([section("/**", "{x: [0, 2.5]}")], ROOT, REFUSED),
    "a YAML alias": (["/**:\n  ros__parameters:\n    a: &v 1.0\n    b: *v\n"], ROOT,
                     REFUSED),
    "refused in a file of another node": (
        [section("other_node", "{x: [1, true]}") + section("/**")], ROOT, REFUSED),
}


def same(a, b) -> bool:
    """Compare received parameters, NaN equal to NaN, lists element by element."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return type(a) is type(b) and a == b
