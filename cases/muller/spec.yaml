# Müller et al. (2008, 2009) pseudo-2-D bubbling bed of poppy seeds.
# Report chapter 3, Table 1. Units are explicit; derived values (k_n, damping,
# DEM step, particle count, monitor boxes) are computed by harness/derived.py.
case: muller
title: Müller cold-flow fluidized bed
report_chapter: 3
solver: cfdDemFoam

geometry: {Lx: 44 mm, Ly: 176 mm, Lz: 10 mm}
mesh:
  cells: [32, 128, 8]          # 1.375 x 1.375 x 1.25 mm cells on the exact bed
  report_cell_size: 1.375 mm   # report: 32 x 128 x 8 cubic cells, dx* = 1.15

gas:
  model: incompressible
  drag_model: GidaspowBlended
  density: 1.2 kg/m3
  viscosity: 1.8e-5 Pa s

particles:
  - {name: poppy_seed, diameter: 1.2 mm, density: 1000 kg/m3}

contact:
  collision_time: 1.0e-4 s
  reference_pair: [1, 1]
  tangential_stiffness_ratio: 0.9
  tangential_damping_ratio: 0.9
  dem_substeps: 32
  pairs:
    - {types: [1, 1], restitution: 0.95, friction: 0.1}
    - {types: [1, wall], restitution: 0.95, friction: 0.1}

inlet:
  velocity: U_in
  # uniform distributor, ramped 0.4 -> 0.6 m/s at 1 s -> 0.9 m/s at 2 s; a run stops
  # ramping at its own U_in
  ramp: [[0 s, 0.4 m/s], [1 s, 0.6 m/s], [2 s, 0.9 m/s]]

initial_bed:
  kind: lattice
  per_cell: 1
  height: 67.375 mm             # 49 dx
  origin: [0 mm, 0 mm, -0.5 mm] # the report's 11 mm deep mesh centred on the 10 mm bed
  count: 9144                   # the report's model (ch. 3): 47 full layers + 120 of 192

# quantities the report summary opens with (canonical names, postproc/RESULTS.md)
headline_quantities: [void_fraction]

monitors:
  # 2dx x 2dx boxes spanning the depth, tiling the width, centred on the mesh edge
  # nearest the experiment's elevation (report ch. 3)
  - {name: voidfraction_y16.5, type: gasVolumeFraction, quantity: void_fraction,
     elevation: 16.5 mm, box_width: 2.75 mm, box_height: 2.75 mm, interval: 0.01 s}
  - {name: voidfraction_y31.625, type: gasVolumeFraction, quantity: void_fraction,
     elevation: 31.625 mm, box_width: 2.75 mm, box_height: 2.75 mm, interval: 0.01 s}
  - {name: velocity_y15.125, type: particleVelocity, quantity: particle_velocity,
     elevation: 15.125 mm, box_width: 2.75 mm, box_height: 2.75 mm, interval: 0.01 s}
  - {name: velocity_y24.75, type: particleVelocity, quantity: particle_velocity,
     elevation: 24.75 mm, box_width: 2.75 mm, box_height: 2.75 mm, interval: 0.01 s}
  - {name: velocity_y34.375, type: particleVelocity, quantity: particle_velocity,
     elevation: 34.375 mm, box_width: 2.75 mm, box_height: 2.75 mm, interval: 0.01 s}

runs:
  - {id: U0.6, conditions: {U_in: 0.6 m/s}}
  - {id: U0.9, conditions: {U_in: 0.9 m/s}}

tiers:
  release:   # the report's protocol: 55 s, 5 s discarded, ten 5 s batches, 100 Hz
    comparable_with_experiment: true
    end_time: 55 s
    averaging: {discard: 5 s, batch_length: 5 s, n_batches: 10}
    write_interval: 0.5 s
  validation:   # the release model, shorter: 3 s start-up (1 s past the 2 s ramp end), ten 0.5 s batches, 100 Hz
    comparable_with_experiment: true
    end_time: 8 s
    averaging: {discard: 3 s, batch_length: 0.5 s, n_batches: 10}
    write_interval: 0.5 s
  nightly:   # a twentieth of release, on the smoke tier's thin slice (2 h budget); the ramp in 0.5 s, eight 0.25 s batches after 0.75 s
    comparable_with_experiment: false
    end_time: 2.75 s
    averaging: {discard: 0.75 s, batch_length: 0.25 s, n_batches: 8}
    write_interval: 0.25 s
    reduce: {Lz: 2.75 mm, schedule_scale: 0.25}
  smoke:     # pipeline check only: a 2.75 mm thin slice, 50 ms, the ramp in 40 ms
    comparable_with_experiment: false
    end_time: 0.05 s
    averaging: {discard: 0.02 s, batch_length: 0.01 s, n_batches: 3}
    sample_interval: 0.002 s
    write_interval: 0.025 s
    reduce: {Lz: 2.75 mm, schedule_scale: 0.02}

notes:
  - "Tangential contact: Coulomb sliding friction F_t = -mu |F_n| t (report ch. 2, history term neglected), LIGGGHTS tangential no_history with gammat = (2/7)/dt_DEM (coupling/README.md, Contacts). tangential_stiffness_ratio and tangential_damping_ratio are the report's k_t/k_n and eta_t/eta_n, kept for the record: this law does not use them and they are not written to in.liggghts."
  - "Exact bed geometry 44 x 176 x 10 mm: the OpenFOAM mesh is 32 x 128 x 8 cells of 1.375 x 1.375 x 1.25 mm (not cubic), so the bed is not an EB box in a larger cubic mesh as in the report; there are no cut cells."
  - "Initial bed: the report's 9144 particles (experiment: 9240) on the sites of one particle per cell of its cubic 1.375 mm mesh (with its 0.5 mm offset in z) where the sphere lies inside the bed, up to 49 dx = 67.375 mm (32 x 6 x 49 = 9408 sites), filled layer by layer from the bottom: 47 full layers of 192, then 120 spread evenly over the 48th (20 in each row of 32), so the lattice reaches 47.5 dx instead of 49 dx. The report does not say which sites its model left empty (9144 is not a whole number of layers or rows); the count sets the bed weight, and the loose lattice (solids fraction 0.35) collapses in the first tenths of a second anyway."
  - "Monitor boxes follow the report's rule (2dx x 2dx, full depth, mesh-edge elevations), not the experiment's MRI voxels."
  - "k_n is computed from tau_coll = 1e-4 s and e = 0.95 with the reduced mass m/2 of a particle pair (report eq. 2): about 447 N/m against the printed 440 N/m."
  - "Nightly tier: the inlet ramp runs 4 x faster (reduce.schedule_scale 0.25: 0.4 -> 0.6 m/s at 0.25 s, -> 0.9 m/s at 0.5 s), and the averaging starts at 0.75 s, 0.25 s after the last ramp point, with eight 0.25 s batches to 2.75 s. On the spec's ramp (U0.9 reaches 0.9 m/s at 2 s) only one of its five 0.5 s batches after 0.25 s lay after the ramp, so the regression refused every U0.9 quantity (fewer than 3 batches after the ramp, harness/regression/batch_test.py) and the nightly could not see a change of Müller's physics at 0.9 m/s (issue 21). It checks the pipeline and regressions, not the physics."
  - "Smoke tier: the inlet ramp runs 50 x faster (reduce.schedule_scale 0.02: 0.4 -> 0.6 m/s over 0-20 ms, -> 0.9 m/s at 40 ms), so that U0.6 and U0.9 differ inside the 50 ms run (on the spec's ramp both are still near 0.4 m/s and their results were identical, issue 21). A pipeline check of the ramp, not its physics."
  - "Smoke tier: the bed is a 2.75 mm thin slice (Lz 10 -> 2.75 mm, one lattice layer in depth, every site of the reduced bed: 1568 particles), 50 ms long, monitors sampled at 500 Hz so that each of the 3 batches holds samples."
  - "Nightly tier: the smoke tier's 2.75 mm thin slice (1568 particles) for 2.75 s, a twentieth of release, so that the whole nightly tier fits 2 hours on 2 cores."
  - "Validation tier: the release model (exact 44 x 176 x 10 mm bed, 32 x 128 x 8 mesh, 9144 particles, both inlet velocities, 100 Hz) with the averaging shortened in length only: 3 s start-up (1 s past the last ramp point at 2 s), then ten 0.5 s batches, 8 s. Sizing, from the cost model of harness/derived.py (C_DEM_S_PER_PARTICLE_STEP = 6e-7 core-s per particle and DEM step, the bench planning figure, not a calibration): 4.1 core-h for U0.6 and 4.2 for U0.9, 8.3 core-h for the tier, 4.1 h on this machine's 2 cores at ideal scaling, so it still fits a 10-12 h night at 40 % parallel efficiency."
  - "Tiers and the experiment: only the validation and release tiers (comparable_with_experiment: true) are the experiment; smoke and nightly runs are pipeline checks, and no agreement metric is computed or reported for them."
