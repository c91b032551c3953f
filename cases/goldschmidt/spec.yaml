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
  - {name: small_glass, diameter: 1.52 mm, density: 2525 kg/m3}   # the report's model (notes)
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
  settling_time: 2 s           # "the first 2 s ... disregarded" (ch. 5): reported t = 0

# quantities the report summary opens with (canonical names, postproc/RESULTS.md)
headline_quantities: [segregation_index]

monitors:
  - {name: typeHeights, type: particleTypeHeight, quantity: mean_height, interval: 1 s}

runs:
  - {id: X1_0.25, conditions: {U_in: 1.15 m/s, X_small: 0.25}}
  - {id: X1_0.75, conditions: {U_in: 1.15 m/s, X_small: 0.75}}

seeds: [1, 2, 3, 4, 5]

tiers:
  release:   # 2 s settling + 60 s, five seeds per mass fraction, 1 Hz mean heights
    comparable_with_experiment: true
    end_time: 62 s
    replicates: 5
    averaging: {method: replicates, discard: 2 s, batch_length: 6 s, n_batches: 10}
    write_interval: 1 s
  validation:   # the release model, shorter: 3 s (1 s past the 2 s ramp end), then ten 1 s batches at 1 Hz, five seeds
    comparable_with_experiment: true
    end_time: 13 s
    replicates: 5
    averaging: {method: replicates, discard: 3 s, batch_length: 1 s, n_batches: 10}
    write_interval: 1 s
  nightly:   # settling + 1.1 s in a 75 x 150 x 15 mm box with a 12 mm static bed (2 h budget)
    comparable_with_experiment: false
    end_time: 3.1 s
    averaging: {method: replicates, discard: 2 s, batch_length: 0.2 s, n_batches: 5}
    sample_interval: 0.1 s
    write_interval: 0.5 s
    reduce: {Lx: 75 mm, Ly: 150 mm, static_height: 12 mm}
  smoke:     # a 75 x 150 x 15 mm box with a 10 mm static bed, 50 ms
    comparable_with_experiment: false
    end_time: 0.05 s
    averaging: {method: replicates, discard: 0.02 s, batch_length: 0.01 s, n_batches: 3}
    sample_interval: 0.002 s
    write_interval: 0.025 s
    reduce: {Lx: 75 mm, Ly: 150 mm, static_height: 10 mm}

notes:
  - "Tangential contact: Coulomb sliding friction F_t = -mu |F_n| t (report ch. 2, history term neglected), LIGGGHTS tangential no_history with gammat = (2/7)/dt_DEM (coupling/README.md, Contacts). tangential_stiffness_ratio and tangential_damping_ratio are the report's k_t/k_n and eta_t/eta_n, kept for the record: this law does not use them and they are not written to in.liggghts."
  - "Exact test section height 700 mm (the report extended it to 750 mm to keep cubic cells); cells 3.75 x 3.74 x 3.75 mm."
  - "One density 2525 kg/m3 for both sizes and one friction per contact kind (0.15 particle-particle, 0.1 particle-wall), as in the report's model; the measured values of Table 3 (rho 2523/2526; mu_11 0.15, mu_22 0.10, mu_1w 0.10, mu_2w 0.09) are not used."
  - "Particle-wall restitution is not given; 0.97 (the particle-particle value) is used."
  - "Small particles d_1 = 1.52 mm (Table 3: 1.51 +- 0.04 mm measured): the one value that reproduces all three numbers the report prints for its model. Eq. 5 gives N_1 = 29367 and 88102 (printed 29400 and '881000', i.e. 88,100 with a stray digit: eq. 5 gives 3 N_1(0.25)), eq. 6 N_2 = 20041 and 6680 (printed 20000 and 6700; N_2 does not depend on d_1), and k_n = 2291.4 N/m (printed 2290.3). With 1.51 mm they would be 29955 / 89864 and 2246.5 N/m (-1.9 %)."
  - "k_n is set so that the small-small pair has tau_coll = 1e-4 s (report eq. 2 with the pair's reduced mass); larger pairs collide longer."
  - "Random placement without overlaps in the whole box, large particles first, reproducible from the replicate seed (harness/seeding.py)."
  - "Time axis: the first 2 s (1.8 s settling at 0.8 m/s, then the ramp to 1.15 m/s) are disregarded, as in the report: initial_bed.settling_time = 2 s is run.json's time_origin, so the mean heights and s(t) start at t = 0 s = 2 s simulated (release: 0-60 s; nightly: 0-1.1 s). The 50 ms smoke tier ends inside the settling: its time_origin is 0 and its curves show the falling particles on the raw time (a pipeline check)."
  - "Nightly samples the mean heights at 10 Hz, smoke at 500 Hz, so that their short runs have samples after the discarded start."
  - "Smoke tier: box 75 x 150 x 15 mm with a 10 mm static bed (counts from eqs. 5-6 on that box), 50 ms: the particles are still falling when it ends."
  - "Nightly tier: box 75 x 150 x 15 mm with a 12 mm static bed, 2 s settling + 1.1 s (reported as 0-1.1 s), so that the whole nightly tier fits 2 hours on 2 cores."
  - "Validation tier: the release model (exact box, eqs. 5-6 counts, both mass fractions, five seeds each, 1 Hz mean heights) with the span shortened in length only: 3 s simulated (1 s past the ramp end at 2 s; reported t = 1 s), then ten 1 s batches at the report's 1 Hz sampling, 13 s. Sizing (cost model of harness/derived.py, C_DEM_S_PER_PARTICLE_STEP = 6e-7 core-s per particle and DEM step, not calibrated): 34.5 core-h per X_1 = 0.25 run and 65.9 per X_1 = 0.75 run, each a night on one 16-core node (4.1 h at ideal scaling); the ten replicates together are 502 core-h, 31 h of one node, so the case needs three nodes for one night (one Slurm task per run)."
  - "Tiers and the experiment: only the validation and release tiers (comparable_with_experiment: true) are the experiment; smoke and nightly runs are pipeline checks, and no agreement metric is computed or reported for them."
