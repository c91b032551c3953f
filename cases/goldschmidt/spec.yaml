# Goldschmidt et al. (2003) bi-disperse segregating bed. Report chapter 5, Table 3.
case: goldschmidt
title: Goldschmidt cold-flow bi-disperse fluidized bed
report_chapter: 5
solver: cfdDemFoam

geometry: {Lx: 150 mm, Ly: 700 mm, Lz: 15 mm}
mesh:
  cells: [40, 187, 4]          # 3.75 x 3.74 x 3.75 mm on the exact 700 mm tall bed
  report_cell_size: 3.75 mm

gas:
  model: incompressible
  drag_model: GidaspowBlended
  density: 1.2 kg/m3
  viscosity: 1.8e-5 Pa s

particles:   # type 1 small, type 2 large; one density 2525 kg/m3 as in the report's model
  - {name: small_glass, diameter: 1.51 mm, density: 2525 kg/m3}
  - {name: large_glass, diameter: 2.49 mm, density: 2525 kg/m3}

contact:
  collision_time: 1.0e-4 s
  reference_pair: [1, 1]       # small-small collision lasts tau_coll
  tangential_stiffness_ratio: 0.9
  tangential_damping_ratio: 0.9
  dem_substeps: 32
  pairs:
    - {types: [1, 1], restitution: 0.97, friction: 0.15}
    - {types: [1, 2], restitution: 0.97, friction: 0.15}
    - {types: [2, 2], restitution: 0.97, friction: 0.15}
    - {types: [1, wall], restitution: 0.97, friction: 0.1}
    - {types: [2, wall], restitution: 0.97, friction: 0.1}

inlet:
  velocity: U_in
  # settle at 0.8 m/s for 1.8 s, then ramp to the experiment's 1.15 m/s by 2.0 s
  ramp: [[0 s, 0.8 m/s], [1.8 s, 0.8 m/s], [2.0 s, 1.15 m/s]]

initial_bed:
  kind: random
  static_height: 150 mm
  packing_fraction: 0.64

monitors:
  - {name: typeHeights, type: particleTypeHeight, quantity: mean_height, interval: 1 s}

runs:
  - {id: X1_0.25, conditions: {U_in: 1.15 m/s, X_small: 0.25}}
  - {id: X1_0.75, conditions: {U_in: 1.15 m/s, X_small: 0.75}}

seeds: [1, 2, 3, 4, 5]

tiers:
  release:   # 2 s settling + 60 s, five seeds per mass fraction, 1 Hz mean heights
    end_time: 62 s
    replicates: 5
    averaging: {method: replicates, discard: 2 s, batch_length: 6 s, n_batches: 10}
    write_interval: 1 s
  nightly:   # settling + 1.1 s in a 75 x 150 x 15 mm box with a 12 mm static bed (2 h budget)
    end_time: 3.1 s
    averaging: {method: replicates, discard: 2 s, batch_length: 0.2 s, n_batches: 5}
    sample_interval: 0.1 s
    write_interval: 0.5 s
    reduce: {Lx: 75 mm, Ly: 150 mm, static_height: 12 mm}
  smoke:     # a 75 x 150 x 15 mm box with a 10 mm static bed, 50 ms
    end_time: 0.05 s
    averaging: {method: replicates, discard: 0.02 s, batch_length: 0.01 s, n_batches: 3}
    sample_interval: 0.002 s
    write_interval: 0.025 s
    reduce: {Lx: 75 mm, Ly: 150 mm, static_height: 10 mm}

notes:
  - "Exact test section height 700 mm (the report extended it to 750 mm to keep cubic cells); cells 3.75 x 3.74 x 3.75 mm."
  - "One density 2525 kg/m3 for both sizes and one friction per contact kind (0.15 particle-particle, 0.1 particle-wall), as in the report's model; the measured values of Table 3 (rho 2523/2526; mu_11 0.15, mu_22 0.10, mu_1w 0.10, mu_2w 0.09) are not used."
  - "Particle-wall restitution is not given; 0.97 (the particle-particle value) is used."
  - "Particle counts follow eqs. 5-6 with d_1 = 1.51 mm: N_1 = 29953 and 89860, N_2 = 20040 and 6680. The report prints 881000 for X_1 = 0.75, a typo for about 88,200; this spec follows the equation."
  - "k_n is set so that the small-small pair has tau_coll = 1e-4 s (2247 N/m against the printed 2290.3 N/m); larger pairs collide longer."
  - "Random placement without overlaps in the whole box, large particles first, reproducible from the replicate seed (harness/seeding.py)."
  - "Nightly samples the mean heights at 10 Hz, smoke at 500 Hz, so that their short runs have samples after the discarded start."
  - "Smoke tier: box 75 x 150 x 15 mm with a 10 mm static bed (counts from eqs. 5-6 on that box), 50 ms: the particles are still falling when it ends."
  - "Nightly tier: box 75 x 150 x 15 mm with a 12 mm static bed, 2 s settling + 1.1 s, so that the whole nightly tier fits 2 hours on 2 cores."
