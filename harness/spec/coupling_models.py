"""Names of the coupling's run-time selectable models (coupling/README.md, "Library
classes" and "How to add a drag law"): the one list of each that the spec validation
(harness.spec.case_spec), the run-folder writers and the tests read. Each name is the C++
class's TypeName; tests/test_extension_points.py holds these lists to coupling/src.
"""

from __future__ import annotations

SOLVERS: tuple[str, ...] = ("cfdDemFoam", "cfdDemRhoFoam")
# GidaspowBlended: MFIX-Exa's continuous Ergun/Wen-Yu blend (the report's law);
# GidaspowSharp: the textbook switch at eps = 0.8 (coupling/README.md, "Drag");
# Beetstra: Beetstra, van der Hoef & Kuipers (2007), monodisperse.
DRAG_MODELS: tuple[str, ...] = ("GidaspowBlended", "GidaspowSharp", "Beetstra")
HEAT_TRANSFER_MODELS: tuple[str, ...] = ("Gunn",)  # Gunn (1978)
ADSORPTION_MODELS: tuple[str, ...] = ("fractionalOrder",)  # report eqs. 7-9
