"""`harness bench`: wall cost of the coupled solver on the Muller bed against its
parts (LIGGGHTS alone, gas alone) and against OpenFOAM's DPMFoam."""
