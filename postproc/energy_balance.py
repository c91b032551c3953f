"""The bed's energy balance over a run, from the solver's monitors/thermal.csv.

cfdDemRhoFoam writes, per thermal log line (coupling/README.md, "Thermal and reacting
coupling"), the sensible enthalpies of particles and gas and the cumulative heat and
boundary flows, continued across a restart. Over the run [t_0, t_end]:

    heat given by the particles   Q_p   = H_p(t_0) - H_p(t_end)
    heat carried out by the gas   Q_out = (enthalpy_out - enthalpy_in) + (H_g(t_end) - H_g(t_0))
    heat lost through the walls   Q_w   = -heat_from_walls - heat_conducted_in

and the measured residual Q_p - (Q_out + Q_w), with the two halves it is made of: the
coupling (Q_p against heat_to_gas, the particle-gas exchange as the gas received it) and
the gas energy equation (heat_to_gas against Q_out + Q_w). Without species the balance is
exact up to the solvers' tolerances; with adsorption the enthalpy of the adsorbed mass has
no column and the gas half does not close (coupling/README.md).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

THERMAL_LOG = "monitors/thermal.csv"
BALANCE_COLUMNS = ("particle_enthalpy", "gas_enthalpy", "heat_to_gas", "enthalpy_in", "enthalpy_out",
                   "heat_from_walls", "heat_conducted_in")

METHOD = (
    "from monitors/thermal.csv between its first and last line: heat given by the particles "
    "Q_p = H_p(t0) - H_p(t_end); carried out by the gas Q_out = (enthalpy_out - enthalpy_in) + H_g(t_end) - H_g(t0); "
    "through walls and other boundaries by conduction Q_w = -(heat_from_walls + heat_conducted_in); "
    "residual Q_p - Q_out - Q_w, split into the coupling part Q_p - heat_to_gas and the gas part "
    "heat_to_gas - Q_out - Q_w; relative to Q_p"
)


def energy_balance(frame: pd.DataFrame) -> dict[str, Any] | None:
    """The balance block of one run (J), or None when the log lacks a column or has under two lines."""
    if any(c not in frame for c in BALANCE_COLUMNS) or len(frame) < 2:
        return None
    first, last = frame.iloc[0], frame.iloc[-1]
    delta = {c: float(last[c] - first[c]) for c in BALANCE_COLUMNS}
    heat_given = -delta["particle_enthalpy"]
    carried_out = delta["enthalpy_out"] - delta["enthalpy_in"] + delta["gas_enthalpy"]
    through_walls = -(delta["heat_from_walls"] + delta["heat_conducted_in"])
    residual = heat_given - carried_out - through_walls
    coupling_residual = heat_given - delta["heat_to_gas"]
    gas_residual = delta["heat_to_gas"] - carried_out - through_walls
    scale = abs(heat_given)

    def relative(x: float) -> float | None:
        return x / scale if scale > 0.0 else None

    return {
        "t_start": float(first["time"]), "t_end": float(last["time"]), "unit": "J",
        "heat_given_by_particles": heat_given,
        "heat_to_gas": delta["heat_to_gas"],
        "heat_carried_out_by_gas": carried_out,
        "enthalpy_in": delta["enthalpy_in"], "enthalpy_out": delta["enthalpy_out"],
        "gas_enthalpy_change": delta["gas_enthalpy"],
        "heat_through_walls": through_walls,
        "residual": residual, "residual_relative": relative(residual),
        "coupling_residual": coupling_residual, "coupling_residual_relative": relative(coupling_residual),
        "gas_residual": gas_residual, "gas_residual_relative": relative(gas_residual),
        "method": METHOD,
        "inputs": {"monitor": THERMAL_LOG, "columns": list(BALANCE_COLUMNS)},
    }


def outlet_temperature(frame: pd.DataFrame) -> tuple[np.ndarray, np.ndarray] | None:
    """(t, outlet gas temperature in K) of the thermal log, None without the column."""
    if "outlet_gas_temperature" not in frame:
        return None
    return frame["time"].to_numpy(dtype=float), frame["outlet_gas_temperature"].to_numpy(dtype=float)
