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
    end_time: 22 s
    averaging: {discard: 2 s, batch_length: 2 s, n_batches: 10}
    write_interval: 0.5 s
  nightly:   # a twentieth of release; a 48 mm shallow bed (8 lattice layers) in a 300 mm box (2 h budget)
    end_time: 1.1 s
    averaging: {discard: 0.1 s, batch_length: 0.2 s, n_batches: 5}
    write_interval: 0.1 s
    reduce: {Ly: 300 mm, bed_height: 48 mm}
  smoke:     # a 36 mm shallow bed (6 lattice layers) in a 300 mm tall box, 50 ms
    end_time: 0.05 s
    averaging: {discard: 0.02 s, batch_length: 0.01 s, n_batches: 3}
    sample_interval: 0.002 s
    write_interval: 0.025 s
    reduce: {Ly: 300 mm, bed_height: 36 mm}

notes:
  - "Exact bed 154 x 1000 x 84 mm instead of the report's 12 mm cubic mesh larger than the bed (its stated 32 x 128 x 8 mesh cannot be 12 mm cells; its bed was 56 mm taller): cells are 13/12 mm in x (5 + 2 + 5, so the jet is exactly two cells), 12 mm in z, 11.9 mm in y."
  - "Jet: 24 x 12 mm (two report cells) instead of the experiment's 22 x 12 mm; U_jet is scaled by 22/24 to keep the volumetric flux (55, 82.5, 59.58 m/s), U_in is not adjusted (0.2 % smaller distributor area), as in the report."
  - "Initial bed: eight per 12 mm report cell (6 mm lattice) up to 816 mm, spheres inside the exact bed: 25 x 136 x 14 = 47600 particles (report: 45076; experiment: 44800)."
  - "Monitors: particle boxes 11 x 10 x 12 mm at y = 15 and 25 mm, independent of the mesh, as in the report; 200 Hz."
  - "Smoke tier: bed 36 mm deep in a 300 mm tall box (2100 particles), 50 ms, 500 Hz sampling."
  - "Nightly tier: a 48 mm shallow bed (8 lattice layers) in a 300 mm tall box, 1.1 s (a twentieth of release), so that the whole nightly tier fits 2 hours on 2 cores."
