"""Where a line may not break: inside a number, a run id, a commit or a date, and between a
number and its unit.

A narrow table cell (page 1 of the PDF, the summary at 390 px) otherwise breaks
"0.0416" after its decimal point or "U0.6" after "U0.", which a reader takes for two
values. Both renderers find the same tokens here: the LaTeX escaper sets each in an
``\\mbox`` (no break, no hyphenation inside), the HTML filter in a ``<span
class="nobr">`` (``white-space: nowrap``). Ranges ("0.0317–0.0885") and lists may still
break at their dash or separator, and the underscore of a quantity name stays a break
point: those are between values, not inside one.
"""

from __future__ import annotations

import re
from collections.abc import Iterator

# A token is letters/digits joined by '.', ',', ':', '-' or '+' (never '_', '/', a space or
# a dash of a range) that holds at least one digit: 0.0416, -0.027, +0.015, U0.6, M75_U1.20
# (as M75 and U1.20), 622cb89, 2026-12-16, y16.4mm, 1,234. A sign directly before a digit
# belongs to it. Longer than MAX_TOKEN it is a hash or a path part, and may break.
_TOKEN = re.compile(r"(?<![A-Za-z0-9.,:+\-])[+\-−]?[A-Za-z0-9]+(?:[.,:\-+][A-Za-z0-9]+)*")
# The unit a number keeps on its line, after one space.
_UNIT = re.compile(r" (%|m/s|mm|cm|m|K|s|J|Pa|kg|g|px)(?![A-Za-z0-9/])")
MAX_TOKEN = 32  # a timestamp 2024-05-01T10:00:00+00:00 (25) stays whole; a git hash (40) may break


def pieces(text: str) -> Iterator[tuple[str, bool]]:
    """``text`` cut into (piece, unbreakable); the unbreakable pieces are the tokens above,
    each with its unit when one follows (the space between kept as a space)."""
    pos = 0
    for m in _TOKEN.finditer(text):
        token = m.group(0)
        if m.start() < pos:  # inside the unit of the token before
            continue
        if not any(c.isdigit() for c in token) or len(token) > MAX_TOKEN:
            continue
        end = m.end()
        unit = _UNIT.match(text, end) if token[-1].isdigit() else None
        if unit:
            end = unit.end()
        if m.start() > pos:
            yield text[pos:m.start()], False
        yield text[m.start():end], True
        pos = end
    if pos < len(text):
        yield text[pos:], False
