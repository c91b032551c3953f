"""Shared behaviour of subcommands whose issue has not landed yet."""

from __future__ import annotations

import sys

# Distinct from 0 (success), 1 (failure) and 2 (bad input), so scripts can tell.
NOT_IMPLEMENTED_EXIT = 3


def not_implemented(command: str, issue: str) -> int:
    print(
        f"harness {command}: not implemented yet (issue: {issue}); nothing was done.",
        file=sys.stderr,
    )
    return NOT_IMPLEMENTED_EXIT
