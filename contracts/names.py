"""Names that become path components, and paths that must stay inside a folder.

Every id that the harness turns into a folder or file name (a case, a run id, a
campaign folder's name, a monitor's CSV) is a *name*: one path component, not
``.`` or ``..``, not empty, not absolute, no separator (issue 22: a run id ``..``
made generate rename the parent of the run folder). ``check_name`` says what is
wrong in one line; ``check_inside`` refuses a path that would leave the folder the
harness was given (after resolving ``..`` and symbolic links).
"""

from __future__ import annotations

import os
import re
from pathlib import Path

# The characters a name may hold; "." and ".." are refused beside it.
NAME_CHARS = re.compile(r"^[A-Za-z0-9_.-]+$")


class NameError_(ValueError):
    """A name that cannot be a single path component, or a path outside its root."""


def name_problem(value: object) -> str | None:
    """Why ``value`` cannot be one path component, or None when it can."""
    if not isinstance(value, str):
        return f"must be a string, not {type(value).__name__}"
    if value == "":
        return "is empty"
    if value in (".", ".."):
        return f"{value!r} is not a name (it means a folder relative to another)"
    if value.startswith("/") or os.path.isabs(value):
        return f"{value!r} is an absolute path, not a name"
    if "/" in value or "\\" in value or (os.sep in value) or (os.altsep and os.altsep in value):
        return f"{value!r} contains a path separator"
    if "\0" in value:
        return f"{value!r} contains a NUL character"
    if not NAME_CHARS.match(value):
        return f"{value!r} may hold only letters, digits, '_', '.' and '-'"
    return None


def check_name(kind: str, value: object) -> str:
    """``value`` when it is a valid name; else NameError_ with one line naming ``kind``."""
    problem = name_problem(value)
    if problem is not None:
        raise NameError_(f"{kind} {problem}")
    assert isinstance(value, str)
    return value


def is_inside(path: Path, root: Path) -> bool:
    """Whether ``path`` (resolved) is ``root`` (resolved) or below it."""
    p, r = Path(path).resolve(), Path(root).resolve()
    return p == r or r in p.parents


def check_inside(path: Path, root: Path, what: str = "path") -> Path:
    """``path`` when it lies strictly below ``root``; else NameError_ in one line."""
    p, r = Path(path).resolve(), Path(root).resolve()
    if r not in p.parents:
        raise NameError_(f"{what} {p} is not inside {r}; refusing to write there")
    return Path(path)
