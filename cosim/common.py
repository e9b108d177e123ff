"""Shared pieces of the co-simulation masters: the result table, the analysis (settled
frequency, mean lift and thrust, energy balance) and the plot. The coupling itself (components,
connections, start values, experiment) is read from the SSP package (cosim/ssp.py).

Every master records the same columns, `vehicle.<name>` and `motor.<name>` at every
communication point, so one analysis serves all.
"""

from __future__ import annotations

import csv
import json
import math
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent

#: Final window for the settled values [s].
WINDOW = 1.0

LOSSES = ["batteryLoss", "copperLoss", "frictionLoss", "gearLoss"]


# ---------------------------------------------------------------------------------------
# Results


def write_csv(path: Path, table: dict[str, np.ndarray]) -> None:
    names = list(table)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for row in zip(*(table[n] for n in names)):
            w.writerow([repr(float(x)) for x in row])


def read_csv(path: Path) -> dict[str, np.ndarray]:
    with open(path) as f:
        r = csv.reader(f)
        names = next(r)
        data = np.array([[float(x) for x in row] for row in r])
    return {n: data[:, i] for i, n in enumerate(names)}


def _cumtrapz(t, y):
    out = np.zeros_like(y)
    out[1:] = np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t))
    return out


@dataclass
class Settled:
    revolutions: int
    start: float
    end: float
    frequency: float
    mean_lift: float
    mean_thrust: float


def settled(t, angle, lift, thrust, window: float = WINDOW) -> Settled:
    """Whole crank revolutions inside the final `window`: crossings of the (continuous)
    crank angle through multiples of 2 pi, linearly interpolated between samples; means are
    trapezoidal integrals between the first and last crossing."""
    turns = np.floor(angle / (2 * math.pi))
    idx = np.nonzero((np.diff(turns) > 0) & (t[:-1] >= t[-1] - window))[0]
    if len(idx) < 2:
        raise ValueError("fewer than two crank-angle crossings in the final window")
    il, it = _cumtrapz(t, lift), _cumtrapz(t, thrust)
    times, lifts, thrusts = [], [], []
    for i in idx:
        target = turns[i + 1] * 2 * math.pi
        s = (target - angle[i]) / (angle[i + 1] - angle[i])
        tc = t[i] + s * (t[i + 1] - t[i])
        # The cumulative integrals between samples: the trapezoid of the linear segment.
        seg = lambda c, y: c[i] + (tc - t[i]) * (y[i] + 0.5 * s * (y[i + 1] - y[i]))  # noqa: E731
        times.append(tc)
        lifts.append(seg(il, lift))
        thrusts.append(seg(it, thrust))
    span = times[-1] - times[0]
    return Settled(
        revolutions=len(times) - 1,
        start=times[0],
        end=times[-1],
        frequency=(len(times) - 1) / span,
        mean_lift=(lifts[-1] - lifts[0]) / span,
        mean_thrust=(thrusts[-1] - thrusts[0]) / span,
    )


def analyse(table: dict[str, np.ndarray], window: float = WINDOW) -> dict:
    """Settled values and the energy balance of a recorded co-simulation."""
    t = table["time"]
    s = settled(t, table["vehicle.crankAngle"], table["vehicle.lift"], table["vehicle.thrust"], window)
    end = {k: float(v[-1]) for k, v in table.items()}
    stored0 = table["vehicle.kineticEnergy"][0] + table["vehicle.potentialEnergy"][0]
    stored = end["vehicle.kineticEnergy"] + end["vehicle.potentialEnergy"] - stored0
    losses = sum(end[f"motor.{n}"] for n in LOSSES)
    e_b = end["motor.batteryEnergy"]
    aero = end["vehicle.aeroWork"]
    residual = e_b - (aero + losses + stored)
    # Leading term of the coupling error: over each step the motor delivers its torque at
    # the held speed w_k, the vehicle takes the held torque at the true speed (trapezoid).
    w, h = table["vehicle.crankSpeed"], np.diff(t)
    estimate = float(np.sum(h * (table["motor.crankTorque"][:-1] * w[:-1]
                                 - table["vehicle.crankTorque"][:-1] * 0.5 * (w[:-1] + w[1:]))))
    return {
        "settled": {
            "window_s": window,
            "revolutions": s.revolutions,
            "from_s": s.start,
            "to_s": s.end,
            "frequency_Hz": s.frequency,
            "mean_lift_N": s.mean_lift,
            "mean_thrust_N": s.mean_thrust,
        },
        "energy": {
            "battery_energy_J": e_b,
            "aero_work_J": aero,
            "losses_J": {n: end[f"motor.{n}"] for n in LOSSES},
            "stored_energy_change_J": stored,
            "motor_shaft_work_J": end["motor.shaftWork"],
            "vehicle_crank_work_J": end["vehicle.crankWork"],
            # battery - (aero + losses + stored) splits exactly into these three:
            "residual_J": residual,
            "residual_relative": residual / e_b,
            "motor_residual_J": e_b - losses - end["motor.shaftWork"],
            "coupling_residual_J": end["motor.shaftWork"] - end["vehicle.crankWork"],
            "coupling_estimate_J": estimate,
            "vehicle_residual_J": end["vehicle.crankWork"] - aero - stored,
        },
        "final": {
            "crank_speed_rad_s": end["vehicle.crankSpeed"],
            "state_of_charge": end["motor.stateOfCharge"],
            "battery_voltage_V": end["motor.batteryVoltage"],
            "battery_current_A": end["motor.batteryCurrent"],
        },
    }


def library_steady_state(throttle: float, timeout: float = 300) -> dict:
    """The `flapping-design drive` summary (steady state, periodic orbit, monolithic run) for
    the default vehicle and motor at `throttle`, computed by the release binary (built by
    cargo if needed) into target/cosim/design-drive."""
    out = ROOT / "target" / "cosim" / f"design-drive-{throttle}"
    cmd = [
        "cargo", "run", "--release", "-q", "-p", "flapping-design", "--",
        "drive", "--throttle", str(throttle), "-o", str(out), "--no-plots", "-q",
    ]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=timeout)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{r.stderr}")
    return json.loads(r.stdout)


def plot(table: dict[str, np.ndarray], path: Path, title: str, f_star: float | None = None) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = table["time"]
    fig, ax = plt.subplots(4, 1, figsize=(10, 13), sharex=True)
    ax[0].plot(t, table["vehicle.crankSpeed"] / (2 * math.pi), label="crank speed / 2 pi")
    if f_star is not None:
        ax[0].axhline(f_star, color="C3", ls="--", lw=1, label=f"library steady state f* = {f_star:.4f} Hz")
    ax[0].set_ylabel("frequency [Hz]")
    ax[0].legend(loc="lower right")
    ax[0].set_title(title)
    ax[1].plot(t, table["vehicle.lift"], lw=0.7, label="lift")
    ax[1].plot(t, table["vehicle.thrust"], lw=0.7, label="thrust")
    ax[1].set_ylabel("force [N]")
    ax[1].legend(loc="upper right")
    ax[2].plot(t, table["motor.batteryVoltage"], label="battery voltage [V]")
    ax[2].plot(t, table["motor.openCircuitVoltage"], "--", color="gray", label="open-circuit voltage [V]")
    ax[2].plot(t, table["motor.batteryCurrent"], lw=0.7, label="battery current [A]")
    ax2 = ax[2].twinx()
    ax2.plot(t, 100 * table["motor.stateOfCharge"], color="C2", label="state of charge [%]")
    ax2.set_ylabel("state of charge [%]")
    ax[2].set_ylabel("voltage [V], current [A]")
    h1, l1 = ax[2].get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax[2].legend(h1 + h2, l1 + l2, loc="center right")
    stored = (
        table["vehicle.kineticEnergy"]
        + table["vehicle.potentialEnergy"]
        - table["vehicle.kineticEnergy"][0]
        - table["vehicle.potentialEnergy"][0]
    )
    losses = sum(table[f"motor.{n}"] for n in LOSSES)
    ax[3].plot(t, table["motor.batteryEnergy"], label="battery energy (int V_oc i_b)")
    ax[3].plot(t, table["vehicle.aeroWork"], label="aerodynamic work")
    ax[3].plot(t, losses, label="motor, gear and battery losses")
    ax[3].plot(t, stored, "--", label="stored mechanical energy change")
    ax[3].set_ylabel("energy [J]")
    ax[3].set_xlabel("time t [s]")
    ax[3].legend(loc="upper left")
    for a in ax:
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
