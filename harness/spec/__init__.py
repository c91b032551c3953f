"""The case model: `cases/<case>/spec.yaml` -> a validated spec and the resolved runs of a tier.

case_spec (pydantic models of spec.yaml, units, tiers), loader (spec files -> specs whose
every run resolves), derived (values derived from a spec's primary ones, one run of a
tier resolved), and the physics every run-folder writer shares: particle_physics (mass,
contact law, lattice and random placement), seeding (initial beds, particles.data),
contact_lines (the LIGGGHTS contact lines), coupling_models (the coupling's run-time
selectable model names). ARCHITECTURE.md has the map.
"""
