# Input uncertainties of the Müller case for the ASME V&V 20 budget
# (postproc/validation_budget.py; read by postproc/uncertainty_tables.py).
#
# Each input: the value the spec uses, its standard uncertainty (same unit, SI), the
# distribution that standard uncertainty was taken from, the one-sided step a study
# variant takes (issue 19: friction 0.1 -> 0.3, restitution 0.95 -> 0.85), and why.
# u_input of a profile point is |dS/dX| u_X per input, dS/dX the study's variant - base
# difference divided by the step (V&V 20-2009 section 4). An input without a study
# variant has no coefficient and the budget names it as missing.
#
# None of these three was measured for the seeds of the experiment as far as the sources
# available to this project say: the report (DOE/NETL-2025/4951, ch. 3 and Table 1)
# gives e = 0.95, mu = 0.1 and d_p = 1.2 mm as simulation settings, and says the seeds
# are moist (the reason MRI was used) and "non-spherical with significant surface
# irregularity". The ranges below are therefore judgements, stated as such; a rectangular
# distribution of half-width a has u = a / sqrt(3) (GUM, JCGM 100:2008, 4.3.7).
inputs:
  - name: friction
    spec_keys: [contact.pairs.friction]   # all pairs (particle-particle and particle-wall)
    value: 0.1
    standard_uncertainty: 0.087           # rectangular on [0.1, 0.4]: 0.3 / sqrt(12)
    distribution: "rectangular on [0.1, 0.4]"
    study_step_to: 0.3
    basis: judgement
    reason: >-
      Sliding friction of moist, irregular poppy seeds has not been measured; the report's
      0.1 is the low end of what it uses (measured 0.10-0.15 +/- 0.01 for smooth glass
      beads in its Goldschmidt case, Table 3; 0.33 and 0.4 set for its Patil and
      Li-Janssen beds, Tables 4-5). Surface irregularity and liquid films both raise the
      effective friction, so the range runs up from the spec value.
  - name: restitution
    spec_keys: [contact.pairs.restitution]
    value: 0.95
    standard_uncertainty: 0.043           # rectangular on [0.80, 0.95]: 0.15 / sqrt(12)
    distribution: "rectangular on [0.80, 0.95]"
    study_step_to: 0.85
    basis: judgement
    reason: >-
      Not measured for the seeds; 0.95 is the report's setting (Table 1). Moisture damps
      an impact (liquid bridges dissipate energy) and glass beads, drier and smoother,
      measure 0.97 +/- 0.01 (report Table 3), so the range runs down from the spec value.
  - name: particle_diameter
    spec_keys: [particles.diameter]
    value: 1.2e-3                         # m
    standard_uncertainty: 0.1e-3          # m
    distribution: "normal, standard deviation 0.1 mm (8 %)"
    study_step_to: null                   # no study variant yet: no coefficient
    basis: judgement
    reason: >-
      The report gives d_p = 1.2 mm (Table 1) with no spread; poppy seeds are kidney-shaped,
      not spheres, so one diameter stands for a distribution of sizes and shapes. An 8 %
      standard uncertainty is assumed for the equivalent diameter; no source available to
      this project states the measured spread.
