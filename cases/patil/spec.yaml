# Patil et al. (2015) hot bed of glass beads cooled by nitrogen. Report chapter 6, Table 4.
case: patil
title: Patil thermal fluidized bed
report_chapter: 6
solver: cfdDemRhoFoam

geometry: {Lx: 80 mm, Ly: 250 mm, Lz: 15 mm}
mesh:
  # 40 x 125 x 8 cells on the exact bed: 2 mm in x and y; z split 2 + 4 + 2
  # (1.75 / 2.0 / 1.75 mm) around the inactive jet patch
  cells: [40, 125, 8]
  report_cell_size: 2 mm       # report: 40 x 128 x 8 cubic 2 mm cells, dx* = 2

gas:
  model: idealGas
  drag_model: GidaspowBlended
  viscosity: 1.75e-5 Pa s
  thermal:
    gas_molar_mass: 0.028013 kg/mol
    gas_heat_capacity: 1041 J/kg/K   # Patil et al. gave 1010 J/kg/K
    gas_conductivity: 0.0254 W/m/K
    outlet_pressure: 101325 Pa
    inlet_temperature: 293.15 K
    gas_initial_temperature: 293.15 K
    wall_temperature: 293.15 K
    particle_initial_temperature: 363.15 K
    particle_heat_capacity: 840 J/kg/K
    heat_transfer_model: Gunn

particles:
  - {name: glass, diameter: 1.0 mm, density: 2500 kg/m3}

contact:
  collision_time: 1.0e-4 s
  reference_pair: [1, 1]
  tangential_stiffness_ratio: 0.9
  tangential_damping_ratio: 0.9
  dem_substeps: 32
  pairs:
    - {types: [1, 1], restitution: 0.97, friction: 0.33}
    - {types: [1, wall], restitution: 0.97, friction: 0.33}

inlet:
  # U_in = U_bg Lx Lz / A_in, A_in = Lx Lz - 32 dx^2 (the jet patch); constant in time
  velocity: U_bg_over_active_area
  jet:   # the inactive jet: a zero-inflow patch of 8 dx x 4 dx, centred
    width: 16 mm
    depth: 8 mm
    x_centre: 40 mm
    z_centre: 7.5 mm
    velocity: zero

initial_bed:
  kind: lattice
  per_cell: 8
  height: 54 mm                  # 27 dx (75 g); the 125 g runs set 88 mm
  origin: [0 mm, 0 mm, -0.5 mm]  # the report's 16 mm deep mesh centred on the bed

# quantities the report summary opens with (canonical names, postproc/RESULTS.md)
headline_quantities: [particle_temperature]

monitors:
  - {name: meanTemperature, type: particleScalarMean, quantity: particle_temperature,
     field: temperature, interval: 0.05 s}

runs:
  - {id: M75_U1.20, conditions: {bed_mass: 75 g, bed_height: 54 mm, U_bg: 1.20 m/s}}
  - {id: M75_U1.54, conditions: {bed_mass: 75 g, bed_height: 54 mm, U_bg: 1.54 m/s}}
  - {id: M75_U1.71, conditions: {bed_mass: 75 g, bed_height: 54 mm, U_bg: 1.71 m/s}}
  - {id: M125_U1.20, conditions: {bed_mass: 125 g, bed_height: 88 mm, U_bg: 1.20 m/s}}
  - {id: M125_U1.54, conditions: {bed_mass: 125 g, bed_height: 88 mm, U_bg: 1.54 m/s}}

tiers:
  release:
    comparable_with_experiment: true
    end_time: 30 s
    averaging: {method: curve, discard: 0 s, batch_length: 3 s, n_batches: 10}
    write_interval: 0.5 s
  validation:   # the release model, shorter: the first 8 s of the cooling curve (ten 0.8 s batches)
    comparable_with_experiment: true
    end_time: 8 s
    averaging: {method: curve, discard: 0 s, batch_length: 0.8 s, n_batches: 10}
    write_interval: 0.5 s
  nightly:   # the first 0.75 s of cooling, beds cut to 7.5 % of their height (2 h budget)
    comparable_with_experiment: false
    end_time: 0.75 s
    averaging: {method: curve, discard: 0 s, batch_length: 0.15 s, n_batches: 5}
    write_interval: 0.25 s
    reduce: {bed_height_scale: 0.075}
  smoke:     # beds cut to 5.6 % of their height (3 and 4.9 mm), 50 ms
    comparable_with_experiment: false
    end_time: 0.05 s
    averaging: {method: curve, discard: 0.02 s, batch_length: 0.01 s, n_batches: 3}
    sample_interval: 0.002 s
    write_interval: 0.025 s
    reduce: {bed_height_scale: 0.056}

notes:
  - "Tangential contact: Coulomb sliding friction F_t = -mu |F_n| t (report ch. 2, history term neglected), LIGGGHTS tangential no_history with gammat = (2/7)/dt_DEM (coupling/README.md, Contacts). tangential_stiffness_ratio and tangential_damping_ratio are the report's k_t/k_n and eta_t/eta_n, kept for the record: this law does not use them and they are not written to in.liggghts."
  - "Exact bed 80 x 250 x 15 mm (the report's mesh was 256 mm tall and 16 mm deep with 25 % cut edge cells); the z cells are 1.75/2.0/1.75 mm so that the jet patch has mesh edges."
  - "Inactive jet: a zero-velocity inlet patch of 8 dx x 4 dx = 16 x 8 mm (the real jet was a 13 mm circle), as in the report; inlet velocities 1.343, 1.724 and 1.914 m/s from U_bg Lx Lz / A_in."
  - "Initial bed: eight per 2 mm report cell (1 mm lattice, the report's z offset), spheres strictly inside the bed: 78 x 14 x 53 = 57876 particles (75.76 g) for 54 mm and 78 x 14 x 87 = 95004 (124.36 g) for 88 mm, the report's counts, so every site is kept (no initial_bed.count)."
  - "The end time of the cooling curves is not given in the report; 30 s is assumed for release."
  - "Gas density is not an input: the ideal-gas density at the outlet pressure and inlet temperature is written to transportProperties as rhoGas for the reference."
  - "Smoke tier: both bed masses cut to 5.6 % of their height (75 g: 3 mm, 2184 particles; 125 g: 4.9 mm), so that the two masses still differ; 50 ms, 500 Hz sampling."
  - "Nightly tier: both bed masses cut to 7.5 % of their height (the 75/125 g ratio kept), the first 0.75 s of cooling, so that the whole nightly tier fits 2 hours on 2 cores."
  - "Validation tier: the release model (exact bed, 57876 / 95004 particles, all five conditions, 20 Hz temperature) with the cooling curve shortened in length only: the first 8 s (ten 0.8 s batches; the curve starts at the hot bed's t = 0, there is no inlet ramp to exclude). Sizing (cost model of harness/derived.py, C_DEM_S_PER_PARTICLE_STEP = 6e-7 core-s per particle and DEM step, not calibrated): 25.1 core-h per 75 g run, 41.0 per 125 g run, 157 core-h for the five runs, 9.8 h on one 16-core node at ideal scaling."
  - "Tiers and the experiment: only the validation and release tiers (comparable_with_experiment: true) are the experiment; smoke and nightly runs are pipeline checks, and no agreement metric is computed or reported for them."
