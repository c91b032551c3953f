"""CFD-DEM validation harness: case specs -> run folders -> local/Slurm runs -> campaign state (map: ARCHITECTURE.md)."""

__version__ = "0.1.0"
