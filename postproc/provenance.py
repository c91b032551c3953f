"""Which code made a results.json, and which code made the campaign it judges.

A campaign's ``campaign.json`` records the commit of the tree that ran it
(harness/execution/campaign_manifest.py, ``git.commit``); the post-processing records
the commit of the tree it runs in. The two differ when a campaign folder made by one
commit is post-processed by another (``make report`` after a code change reuses
``campaigns/<tier>``: its finished runs are not rerun). The readers (``harness
compare``, the pipeline, the report) then say "made by commit X (this tree is Y)"
instead of judging the old runs as this tree's (contracts/RESULTS.md, "provenance").
"""

from __future__ import annotations

import datetime as dt
import subprocess
from pathlib import Path
from typing import Any

REPO_ROOT = Path(__file__).resolve().parents[1]


def tree_commit(repo: Path = REPO_ROOT) -> tuple[str | None, bool | None]:
    """(HEAD commit, whether tracked files differ from it) of the tree this code is in;
    (None, None) outside a git checkout (a copied tree, an unpacked archive)."""
    try:
        commit = subprocess.run(["git", "-C", str(repo), "rev-parse", "HEAD"],
                                capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(repo), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, check=True).stdout.strip() != ""
    except (OSError, subprocess.CalledProcessError):
        return None, None
    return commit or None, dirty


def campaign_commit(manifest: dict[str, Any]) -> tuple[str | None, bool | None]:
    """(commit, dirty) that campaign.json records: ``git.commit``/``git.dirty`` as the
    harness writes them, or flat ``git_commit``/``git_dirty``."""
    git = manifest.get("git")
    if isinstance(git, dict):
        commit, dirty = git.get("commit"), git.get("dirty")
    else:
        commit, dirty = manifest.get("git_commit"), manifest.get("git_dirty")
    return (str(commit) if commit else None), (bool(dirty) if isinstance(dirty, bool) else None)


def same_commit(a: str | None, b: str | None) -> bool | None:
    """Whether two commits are the same (a short id matches its full id); None when
    either is unknown."""
    if not a or not b:
        return None
    return a.startswith(b) or b.startswith(a)


def provenance(manifest: dict[str, Any], repo: Path = REPO_ROOT) -> dict[str, Any]:
    """The results.json ``provenance`` block of a campaign post-processed now."""
    made_by, made_dirty = campaign_commit(manifest)
    tree, tree_dirty = tree_commit(repo)
    return {
        "campaign_commit": made_by,
        "campaign_dirty": made_dirty,
        "postprocessed_commit": tree,
        "postprocessed_dirty": tree_dirty,
        "postprocessed_at": dt.datetime.now().astimezone().isoformat(timespec="seconds"),
        "same_commit": same_commit(made_by, tree),
    }
