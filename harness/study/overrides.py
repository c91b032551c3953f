"""Override paths: a dotted path into a case spec's mapping and the value it sets.

A path is the spec.yaml keys from the top, joined by dots, with ``[i]`` for the i-th
item of a list and ``[*]`` for every item::

    contact.collision_time              "2e-4 s"
    contact.pairs[*].friction           0.3          (every pair, walls included)
    contact.pairs[1].restitution        0.85         (the second pair only)
    mesh.cells                          [16, 64, 4]
    gas.drag_model                      Beetstra
    tiers.validation.averaging.batch_length   "1 s"

The value is written as the spec writes it (with its unit) and replaces the spec's
value whole. A list index must exist; a key a mapping does not hold is added, so that
an optional key the spec leaves out (``tiers.validation.max_delta_t``) can be set, and
the spec's own validation refuses a key that is none of its keys ("unknown key").
Pure functions on plain data: the copy is the caller's (plan.py).
"""

from __future__ import annotations

import re
from typing import Any

_SEGMENT = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)((?:\[(?:\d+|\*)\])*)$")
_INDEX = re.compile(r"\[(\d+|\*)\]")


class OverrideError(ValueError):
    """A path that cannot be applied to the spec mapping (the message says why, one line)."""


Step = str | int  # a mapping key, a list index, or "*" (every item)


def parse_path(path: str) -> list[Step]:
    """'contact.pairs[*].friction' -> ['contact', 'pairs', '*', 'friction']."""
    if not isinstance(path, str) or not path.strip():
        raise OverrideError("an override path is text like 'contact.collision_time'")
    steps: list[Step] = []
    for part in path.split("."):
        m = _SEGMENT.match(part)
        if not m:
            raise OverrideError(f"{path!r} is not a path of spec keys (key, key[0], key[*], joined by '.')")
        steps.append(m.group(1))
        for index in _INDEX.findall(m.group(2)):
            steps.append("*" if index == "*" else int(index))
    return steps


def _show(steps: list[Step]) -> str:
    out = ""
    for s in steps:
        out += f"[{s}]" if isinstance(s, int) or s == "*" else (("." if out else "") + s)
    return out


def apply_override(data: Any, path: str, value: Any) -> list[str]:
    """Set ``value`` at ``path`` in ``data`` (changed in place); returns the concrete
    paths set ('contact.pairs[0].friction', ...). OverrideError when a step does not
    fit the spec's shape (an index past the end, a key into a list, ...)."""
    steps = parse_path(path)
    done: list[str] = []

    def walk(node: Any, k: int) -> None:
        step, last = steps[k], k == len(steps) - 1
        here = _show(steps[:k]) or "(top level)"
        if isinstance(step, str) and step != "*":
            if not isinstance(node, dict):
                raise OverrideError(f"{here} is a {_kind(node)}, not a mapping of keys")
            if last:
                node[step] = value
                done.append(_show(steps))
                return
            if step not in node or node[step] is None:
                node[step] = {}  # an optional section the spec leaves out
            walk(node[step], k + 1)
            return
        if not isinstance(node, list):
            raise OverrideError(f"{here} is a {_kind(node)}, not a list")
        indices = range(len(node)) if step == "*" else [step]
        if step != "*" and not 0 <= int(step) < len(node):
            raise OverrideError(f"{here} has {len(node)} items (0..{len(node) - 1})")
        if not node:
            raise OverrideError(f"{here} is an empty list")
        for i in indices:
            if last:
                node[i] = value
                done.append(_show([*steps[:k], i]))
            else:
                sub = steps[:k] + [i] + steps[k + 1:]
                _walk_concrete(node[i], k + 1, sub)

    def _walk_concrete(node: Any, k: int, concrete: list[Step]) -> None:
        # the rest of the path below one item of a [*]: report it with its index
        nonlocal steps
        saved = steps
        steps = concrete
        try:
            walk(node, k)
        finally:
            steps = saved

    walk(data, 0)
    return done


def _kind(node: Any) -> str:
    if isinstance(node, dict):
        return "mapping"
    if isinstance(node, list):
        return "list"
    return f"value ({node!r})"


def top_key(path: str) -> str:
    """The first key of a path ('tiers' for 'tiers.validation.end_time')."""
    first = parse_path(path)[0]
    return str(first)
