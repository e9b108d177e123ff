"""What a campaign measures of each run: the METRICS (name: meaning) and `metrics`, which
reduces one recorded co-simulation to them. campaign.py computes them, campaign_report.py
summarises them; both read them from here (no import between the two goes back)."""

from __future__ import annotations

import numpy as np

from . import common

METRICS = {
    "frequency_Hz": "settled flapping frequency: whole crank revolutions in the final window / their duration",
    "revolutions": "number of whole revolutions in the final window",
    "mean_lift_N": "mean lift over those revolutions",
    "mean_thrust_N": "mean thrust over those revolutions",
    "mean_battery_power_W": "battery energy (V_oc i_b) delivered over those revolutions / their duration",
    "final_crank_speed_rad_s": "crank speed at the stop time",
    "battery_energy_J": "battery energy delivered from the start to the stop time",
    "final_state_of_charge": "state of charge at the stop time",
    "energy_residual_J": "battery energy - (aero work + losses + stored mechanical energy change); vehicle alone: crank work - aero work - stored change",
    "energy_residual_relative": "energy_residual_J / battery energy (vehicle alone: / crank work)",
    "time_to_cutoff_s": "first time the cutoff output is non-zero (null: no cutoff before the stop time, or the drive has no such output)",
}


def metrics(table: dict[str, np.ndarray], window: float, cutoff: str | None) -> dict[str, float | None]:
    """The METRICS of one recorded run."""
    out: dict[str, float | None] = dict.fromkeys(METRICS)
    t = table["time"]
    out["final_crank_speed_rad_s"] = float(table["vehicle.crankSpeed"][-1])
    try:
        s = common.settled(t, table["vehicle.crankAngle"], table["vehicle.lift"], table["vehicle.thrust"], window)
    except ValueError:
        s = None
    if s is not None:
        out.update(frequency_Hz=s.frequency, revolutions=float(s.revolutions), mean_lift_N=s.mean_lift, mean_thrust_N=s.mean_thrust)
    stored = (table["vehicle.kineticEnergy"][-1] + table["vehicle.potentialEnergy"][-1]
              - table["vehicle.kineticEnergy"][0] - table["vehicle.potentialEnergy"][0])
    if "motor.batteryEnergy" in table:
        e = table["motor.batteryEnergy"]
        if s is not None:
            out["mean_battery_power_W"] = float((np.interp(s.end, t, e) - np.interp(s.start, t, e)) / (s.end - s.start))
        out["battery_energy_J"] = float(e[-1])
        out["final_state_of_charge"] = float(table["motor.stateOfCharge"][-1])
        losses = sum(table[f"motor.{n}"][-1] for n in common.LOSSES)
        res = e[-1] - (table["vehicle.aeroWork"][-1] + losses + stored)
        out["energy_residual_J"] = float(res)
        out["energy_residual_relative"] = float(res / e[-1])
    else:
        w = table["vehicle.crankWork"][-1]
        res = w - table["vehicle.aeroWork"][-1] - stored
        out["energy_residual_J"] = float(res)
        out["energy_residual_relative"] = float(res / w) if w else None
    if cutoff is not None and cutoff in table:
        on = np.nonzero(table[cutoff] != 0)[0]
        out["time_to_cutoff_s"] = float(t[on[0]]) if len(on) else None
    return out
