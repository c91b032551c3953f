# Li et al. (2015) / Janssen (2016) CO2 adsorption on zeolite 13X. Report chapter 7, Tables 5-6.
case: li_janssen
title: Li-Janssen adsorbing fluidized bed
report_chapter: 7
solver: cfdDemRhoFoam

geometry: {Lx: 80 mm, Ly: 250 mm, Lz: 15 mm}
mesh:
  cells: [20, 63, 4]           # 4 x 3.97 x 3.75 mm cells on the exact bed
  report_cell_size: 4 mm       # report: 24 x 64 x 4 cubic 4 mm cells, dx* = 2.1

gas:
  model: idealGas
  drag_model: GidaspowBlended
  viscosity: 1.782e-5 Pa s
  thermal:
    gas_molar_mass: 0.028013 kg/mol   # N2 before the CO2 feed
    gas_heat_capacity: mixture
    gas_conductivity: 0.0259 W/m/K
    outlet_pressure: 98320 Pa
    inlet_temperature: 289.15 K
    gas_initial_temperature: 289.15 K
    wall_temperature: 302.5 K          # Janssen; Li et al. used 300 K
    particle_initial_temperature: 297 K
    particle_heat_capacity: 760 J/kg/K
    heat_transfer_model: Gunn
  species:
    molar_masses: {N2: 0.028013 kg/mol, CO2: 0.04401 kg/mol}
    # ideal-gas c_p at 300 K (not in the report, which says "mixture")
    heat_capacities: {N2: 1041 J/kg/K, CO2: 846 J/kg/K}
    diffusivity: 16e-6 m2/s
    carrier: N2
    feed: CO2
    feed_ramp_start: 3.75 s     # CO2 up / N2 down linearly over 0.5 s
    feed_ramp_duration: 0.5 s
    initial_state_time: 4 s     # t = 4 s is the experiment's time zero
    adsorption:                 # eqs. 7-9
      pre_exponential: 1.5e-5 1/s
      activation_energy: -29.38 kJ/mol
      order: 2.47
      equilibrium_coefficient: 0.17
      equilibrium_exponent: 0.3
      heat_of_adsorption: -30 kJ/mol
      heat_of_adsorption_per_mass: -6.82e5 J/kg
      equilibrium_table: [[0.2, 0.10], [0.4, 0.13], [0.6, 0.15], [0.8, 0.16], [1.0, 0.17]]

particles:
  - {name: zeolite_13X, diameter: 1.9 mm, density: 1100 kg/m3}

contact:
  collision_time: 1.0e-4 s
  reference_pair: [1, 1]
  tangential_stiffness_ratio: 0.9
  tangential_damping_ratio: 0.9
  dem_substeps: 32
  pairs:
    - {types: [1, 1], restitution: 0.95, friction: 0.4}
    - {types: [1, wall], restitution: 0.95, friction: 0.2}

inlet:
  velocity: U_in               # uniform, constant in time (no jet in this case)

initial_bed:
  kind: lattice
  per_cell: 8
  height: 92 mm                   # 23 dx
  origin: [-8 mm, 0 mm, -0.5 mm]  # the report's 96 x 16 mm mesh centred on the bed
  count: 10508                    # the report's model (ch. 7, 41.5 g): 43 full layers + 188 of 240

# quantities the report summary opens with (canonical names, postproc/RESULTS.md)
headline_quantities: [particle_temperature]

monitors:
  - {name: meanTemperature, type: particleScalarMean, quantity: particle_temperature,
     field: temperature, interval: 0.05 s}

runs:
  - {id: Y0.2, conditions: {U_in: 1.2 m/s, Y_CO2: 0.2}}
  - {id: Y0.4, conditions: {U_in: 1.2 m/s, Y_CO2: 0.4}}
  - {id: Y0.6, conditions: {U_in: 1.2 m/s, Y_CO2: 0.6}}

tiers:
  release:
    comparable_with_experiment: true
    end_time: 34 s
    averaging: {method: curve, discard: 4 s, batch_length: 3 s, n_batches: 10}
    write_interval: 0.5 s
  validation:   # the release protocol itself: it already fits a night on one 16-core node
    comparable_with_experiment: true
    end_time: 34 s
    averaging: {method: curve, discard: 4 s, batch_length: 3 s, n_batches: 10}
    write_interval: 0.5 s
  nightly:   # must pass the CO2 feed (3.75-4.25 s), so longer than a twentieth; a 9 mm bed (2 h budget)
    comparable_with_experiment: false
    end_time: 4.5 s
    averaging: {method: curve, discard: 0 s, batch_length: 0.9 s, n_batches: 5}
    write_interval: 0.5 s
    reduce: {bed_height: 9 mm}
  smoke:     # three lattice layers (6 mm bed), 50 ms, the CO2 feed at 37.5-42.5 ms
    comparable_with_experiment: false
    end_time: 0.05 s
    averaging: {method: curve, discard: 0.02 s, batch_length: 0.01 s, n_batches: 3}
    sample_interval: 0.002 s
    write_interval: 0.025 s
    reduce: {bed_height: 6 mm, schedule_scale: 0.01}

notes:
  - "Tangential contact: Coulomb sliding friction F_t = -mu |F_n| t (report ch. 2, history term neglected), LIGGGHTS tangential no_history with gammat = (2/7)/dt_DEM (coupling/README.md, Contacts). tangential_stiffness_ratio and tangential_damping_ratio are the report's k_t/k_n and eta_t/eta_n, kept for the record: this law does not use them and they are not written to in.liggghts."
  - "Exact bed 80 x 250 x 15 mm; cells 4 x 3.97 x 3.75 mm (the report: 4 mm cubes, two full and two cut cells in depth)."
  - "Initial bed: the report's 10508 particles (41.51 g; report about 41.5 g; experiment 40 g) on the sites of eight per 4 mm report cell (2 mm lattice, the report's x and z offsets) where the sphere lies inside the bed, up to 92 mm (40 x 46 x 6 = 11040 sites, 43.6 g), filled layer by layer from the bottom: 43 full layers of 240, then 188 spread evenly over the 44th, so the lattice reaches about 88 mm instead of 92 mm (the report does not say which sites its model left empty)."
  - "Inlet CO2 mass fractions are computed from the mole fractions with W_N2 = 0.028013 and W_CO2 = 0.04401 kg/mol (0.282, 0.5116, 0.7021)."
  - "Gas initial temperature is not stated; the inlet temperature 289.15 K is assumed. The end time is not stated; 30 s after the 4 s initial state is assumed for release."
  - "Nightly runs 4.5 s so that the CO2 feed (3.75-4.25 s) is inside it."
  - "Smoke tier: the feed schedule runs 100 x faster (reduce.schedule_scale 0.01: the CO2 ramp over 37.5-42.5 ms, the initial state, the curve's time zero, at 40 ms), so that the temperature curve has points and the three Y_CO2 differ inside the 50 ms run (on the spec's schedule the curve was empty and the runs identical, issue 21). A pipeline check of the feed and adsorption path, not its physics."
  - "Smoke tier: a 6 mm bed (3 full lattice layers, 720 particles), 50 ms, 500 Hz sampling."
  - "Nightly tier: a 9 mm bed (4 full lattice layers, 960 particles), 4.5 s (past the end of the CO2 ramp at 4.25 s), so that the whole nightly tier fits 2 hours on 2 cores."
  - "Validation tier: the release protocol itself (exact bed, 10508 particles, all three feeds, from the 4 s initial state ten 3 s batches, 34 s), because it already fits: by the cost model of harness/derived.py (C_DEM_S_PER_PARTICLE_STEP = 6e-7 core-s per particle and DEM step, not calibrated) 19.1 core-h per run, 57.4 core-h for the three runs, 3.6 h on one 16-core node at ideal scaling."
  - "Tiers and the experiment: only the validation and release tiers (comparable_with_experiment: true) are the experiment; smoke and nightly runs are pipeline checks, and no agreement metric is computed or reported for them."
