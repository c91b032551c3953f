# Link et al. (2005) spout-fluidized bed, cases B1-B3. Report chapter 4, Table 2.
case: link
title: Link cold-flow spout-fluidized bed
report_chapter: 4
solver: cfdDemFoam

geometry: {Lx: 154 mm, Ly: 1000 mm, Lz: 84 mm}
mesh:
  # 12 x 84 x 7 cells on the exact bed; the x cells are split 5 + 2 + 5 around the
  # 24 mm jet (13 mm and 12 mm wide), z cells are 12 mm, y cells 11.9 mm
  cells: [12, 84, 7]
  report_cell_size: 12 mm      # report: dx = 12 mm, dx* = 2.97

gas:
  model: incompressible
  drag_model: GidaspowBlended
  density: 1.2 kg/m3
  viscosity: 1.8e-5 Pa s

particles:
  - {name: glass, diameter: 4.04 mm, density: 2526 kg/m3}

contact:
  collision_time: 1.0e-4 s
  reference_pair: [1, 1]
  tangential_stiffness_ratio: 0.9
  tangential_damping_ratio: 0.9
  dem_substeps: 32
  pairs:
    - {types: [1, 1], restitution: 0.97, friction: 0.1}
    - {types: [1, wall], restitution: 0.97, friction: 0.1}

inlet:
  velocity: U_in             # background distributor, constant in time
  jet:
    # two report cells: 24 mm wide (experiment 22 mm), 12 mm deep, centred; its
    # velocity is scaled by 22/24 to keep the experiment's volumetric flux
    width: 24 mm
    depth: 12 mm
    x_centre: 77 mm
    z_centre: 42 mm
    velocity: condition
    reported_width: 22 mm

initial_bed:
  kind: lattice
  per_cell: 8
  height: 816 mm                # 68 dx
  origin: [0 mm, 0 mm, -6 mm]   # report mesh flush with x = 0, 96 mm deep centred in z
  count: 45076                  # the report's model (ch. 4): 128 full layers + 276 of 350

# quantities the report summary opens with (canonical names, postproc/RESULTS.md)
headline_quantities: [particle_vertical_velocity, particle_vertical_velocity_std]

monitors:
  # 14 boxes of 11 x 10 x 12 mm across the width, centred on the jet depth (ch. 4)
  - {name: velocity_y15, type: particleVelocity, quantity: particle_velocity,
     elevation: 15 mm, box_width: 11 mm, box_height: 10 mm, z_range: [36 mm, 48 mm],
     interval: 0.005 s}
  - {name: velocity_y25, type: particleVelocity, quantity: particle_velocity,
     elevation: 25 mm, box_width: 11 mm, box_height: 10 mm, z_range: [36 mm, 48 mm],
     interval: 0.005 s}

runs:
  - {id: B1, conditions: {U_in: 2.5 m/s, U_jet: 60 m/s}}   # intermediate spout-fluidization
  - {id: B2, conditions: {U_in: 2.5 m/s, U_jet: 90 m/s}}   # spouting with aeration
  - {id: B3, conditions: {U_in: 3.5 m/s, U_jet: 65 m/s}}   # jet in fluidized bed

tiers:
  release:   # 2 s start-up, ten 2 s batches, 200 Hz
    comparable_with_experiment: true
    end_time: 22 s
    averaging: {discard: 2 s, batch_length: 2 s, n_batches: 10}
    write_interval: 0.5 s
  validation:   # the release model, shorter: the report's 2 s start-up, ten 1 s batches, 200 Hz
    comparable_with_experiment: true
    end_time: 12 s
    averaging: {discard: 2 s, batch_length: 1 s, n_batches: 10}
    write_interval: 0.5 s
  nightly:   # a twentieth of release; a 48 mm shallow bed (8 lattice layers) in a 300 mm box (2 h budget)
    comparable_with_experiment: false
    end_time: 1.1 s
    averaging: {discard: 0.1 s, batch_length: 0.2 s, n_batches: 5}
    write_interval: 0.1 s
    reduce: {Ly: 300 mm, bed_height: 48 mm}
  smoke:     # a 36 mm shallow bed (6 lattice layers) in a 300 mm tall box, 50 ms
    comparable_with_experiment: false
    end_time: 0.05 s
    averaging: {discard: 0.02 s, batch_length: 0.01 s, n_batches: 3}
    sample_interval: 0.002 s
    write_interval: 0.025 s
    reduce: {Ly: 300 mm, bed_height: 36 mm}

notes:
  - "Tangential contact: Coulomb sliding friction F_t = -mu |F_n| t (report ch. 2, history term neglected), LIGGGHTS tangential no_history with gammat = (2/7)/dt_DEM (coupling/README.md, Contacts). tangential_stiffness_ratio and tangential_damping_ratio are the report's k_t/k_n and eta_t/eta_n, kept for the record: this law does not use them and they are not written to in.liggghts."
  - "Exact bed 154 x 1000 x 84 mm instead of the report's 12 mm cubic mesh larger than the bed (its stated 32 x 128 x 8 mesh cannot be 12 mm cells; its bed was 56 mm taller): cells are 13/12 mm in x (5 + 2 + 5, so the jet is exactly two cells), 12 mm in z, 11.9 mm in y."
  - "Jet: 24 x 12 mm (two report cells) instead of the experiment's 22 x 12 mm; U_jet is scaled by 22/24 to keep the volumetric flux (55, 82.5, 59.58 m/s), U_in is not adjusted (0.2 % smaller distributor area), as in the report."
  - "Initial bed: the report's 45076 particles (experiment: 44800) on the sites of eight per 12 mm report cell (6 mm lattice) up to 816 mm where the sphere lies inside the exact bed (25 x 136 x 14 = 47600 sites), filled layer by layer from the bottom: 128 full layers of 350, then 276 spread evenly over the 129th, so the lattice reaches about 773 mm instead of 816 mm (the report's model was 56 mm taller and does not say which sites it left empty)."
  - "Monitors: particle boxes 11 x 10 x 12 mm at y = 15 and 25 mm, independent of the mesh, as in the report; 200 Hz."
  - "Smoke tier: bed 36 mm deep in a 300 mm tall box (every lattice site of it: 2100 particles), 50 ms, 500 Hz sampling."
  - "Nightly tier: a 48 mm shallow bed (8 full lattice layers, 2800 particles) in a 300 mm tall box, 1.1 s (a twentieth of release), so that the whole nightly tier fits 2 hours on 2 cores."
  - "Validation tier: the release model (exact bed, 45076 particles, all three jets, 200 Hz) with the averaging shortened in length only: the report's 2 s start-up (no inlet ramp: more than 1 s after t = 0), then ten 1 s batches, 12 s. Sizing (cost model of harness/derived.py, C_DEM_S_PER_PARTICLE_STEP = 6e-7 core-s per particle and DEM step, not calibrated): 29.1 core-h per run, 87.4 core-h for the three runs, 5.5 h on one 16-core node at ideal scaling."
  - "Tiers and the experiment: only the validation and release tiers (comparable_with_experiment: true) are the experiment; smoke and nightly runs are pipeline checks, and no agreement metric is computed or reported for them."
