"""Physics verification of the CFD-DEM coupling (`harness verify`).

One module per check, a registry (``registry.CHECKS``) that `harness verify` and
tests/test_verification.py both use, and pure analytic references in
``references``.
"""
