"""results.json: the file `postproc` writes per run and per campaign, and `report` and the
regression (`harness compare`) read (contracts/RESULTS.md has its keys).

What writer and readers share in code: the file name, the schema version, and the form
of the file (strict JSON: a number that cannot be computed, nan or inf, is ``null``;
written atomically, so a reader never sees half a file). Imports nothing of the project.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

RESULTS_JSON = "results.json"
RESULTS_SCHEMA = 1
# a parameter study's statistics beside its campaign's results.json (RESULTS.md, "Per study")
STUDY_RESULTS_JSON = "study_results.json"
STUDY_RESULTS_SCHEMA = 1


def to_json_safe(obj: Any) -> Any:
    """nan/inf -> null and numpy scalars -> Python, so that the file is strict JSON."""
    if isinstance(obj, dict):
        return {k: to_json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_json_safe(v) for v in obj]
    if isinstance(obj, (np.floating, float)):
        return float(obj) if math.isfinite(obj) else None
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def write_json_atomic(path: Path, data: Any) -> None:
    """Write JSON through a temporary file in the same folder, so readers never see half a file."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            json.dump(data, fh, indent=1, allow_nan=False)
            fh.write("\n")
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
