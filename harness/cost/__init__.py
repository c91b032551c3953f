"""What a run costs, and the yardstick its wall time is measured against (README "Cost model").

model (the cost model of a coupled run: pure functions, and its fit), calibration_file
(this machine's coefficients as `harness calibrate` writes them, and the choice of the
model a command prices with), workloads (the short coupled runs `harness calibrate`
times), bed_states (contact pairs, velocity factor and DEM work measured on a finished
campaign's runs), machine_calibration (the fixed Debian-only workload every campaign
times per host: <campaign>/calibration.json, the unit of the regression's wall times).
"""
