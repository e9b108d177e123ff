"""Shared pieces of the co-simulation masters: the coupling's variable names, the result
table, the analysis (settled frequency, mean lift and thrust, energy balance) and the plot.

Both masters record the same columns, `vehicle.<name>` and `motor.<name>` at every
communication point, so one analysis serves both.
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
VEHICLE_FMU = ROOT / "target" / "fmu" / "FlappingWing.fmu"
MOTOR_FMU = ROOT / "target" / "fmu" / "DcMotorDrive.fmu"

#: Throttle of the delivered runs: the motor crate's throttle for 22 rad/s (3.5 Hz) at the
#: constant-speed mean load on a fresh battery (`flapping-design drive` uses the same).
THROTTLE = 0.843
#: Communication step [s] and end time [s] of the delivered runs.
STEP = 1e-3
T_END = 5.0
#: Final window for the settled values [s].
WINDOW = 1.0

#: The two connections: (from, output) -> (to, input).
CONNECTIONS = [
    (("motor", "crankTorque"), ("vehicle", "crankTorque")),
    (("vehicle", "crankSpeed"), ("motor", "crankSpeed")),
]

VEHICLE_OUTPUTS = [
    "crankAngle",
    "crankSpeed",
    "crankTorque",
    "lift",
    "thrust",
    "aeroPower",
    "kineticEnergy",
    "potentialEnergy",
    "crankWork",
    "aeroWork",
]

MOTOR_OUTPUTS = [
    "crankTorque",
    "crankSpeed",
    "motorCurrent",
    "batteryCurrent",
    "batteryVoltage",
    "openCircuitVoltage",
    "stateOfCharge",
    "motorSpeed",
    "batteryEnergy",
    "batteryLoss",
    "copperLoss",
    "frictionLoss",
    "gearLoss",
    "shaftWork",
]

LOSSES = ["batteryLoss", "copperLoss", "frictionLoss", "gearLoss"]

#: Names of the motor FMU's reflected-inertia variable that the masters look for, in order.
INERTIA_NAMES = ["reflectedInertia", "driveInertia", "crankInertia"]


def reflected_inertia_default() -> float:
    """N^2 J_rotor of the motor crate's defaults (45^2 x 0.53e-7 kg m^2)."""
    return 45.0**2 * 0.53e-7


def motor_inertia_from_description(md) -> tuple[float, str]:
    """The motor's rotor inertia reflected to the crank from an fmpy model description:
    an exposed variable (one of INERTIA_NAMES) if present, else gearRatio^2 * rotorInertia
    from its parameters, else the crate's default. Returns (value, where it came from)."""
    by_name = {v.name: v for v in md.modelVariables}
    for n in INERTIA_NAMES:
        v = by_name.get(n)
        if v is not None and v.start is not None:
            return float(v.start), f"motor FMU variable `{n}`"
    ratio = next((by_name[n] for n in ("gearRatio", "gearboxRatio", "ratio") if n in by_name), None)
    rotor = next((by_name[n] for n in ("rotorInertia", "motorInertia") if n in by_name), None)
    if ratio is not None and rotor is not None and ratio.start and rotor.start:
        return (
            float(ratio.start) ** 2 * float(rotor.start),
            f"motor FMU parameters `{ratio.name}`^2 x `{rotor.name}`",
        )
    return reflected_inertia_default(), "dc-motor-drive defaults N^2 J_rotor (not exposed by the FMU)"


# ---------------------------------------------------------------------------------------
# A stand-in motor for dry runs of the master logic before DcMotorDrive.fmu exists. It is a
# Python transcription of motor/src/drive.rs with the crate's defaults; the delivered runs
# and the tests use the real FMU.


class StandInMotor:
    """Slave-like stand-in for DcMotorDrive: holds crankSpeed over a step and integrates the
    state of charge and the energy integrals with the classical RK4 (crankSpeed held)."""

    k = 2.67e-3
    r_m = 1.1
    i0 = 0.030
    j_rotor = 0.53e-7
    w_s = 0.01 * 10_600.0 * math.pi / 30.0
    ratio = 45.0
    eta = 0.70
    r_b = 0.080
    capacity_c = 0.240 * 3600.0
    ocv = ([0.0, 0.30, 0.55, 0.75, 0.87, 1.0], [3.5, 3.8, 3.9, 4.0, 4.1, 4.2])

    def __init__(self, throttle: float, soc0: float = 1.0):
        self.values = {"throttle": throttle, "crankSpeed": 0.0}
        self.state = np.array([soc0, 0, 0, 0, 0, 0, 0], dtype=float)

    def operating(self, soc: float, w: float) -> dict:
        d = min(max(self.values["throttle"], 0.0), 1.0)
        v_oc = float(np.interp(min(max(soc, 0.0), 1.0), *self.ocv))
        w_m = self.ratio * w
        i_m = (d * v_oc - self.k * w_m) / (self.r_m + d * d * self.r_b)
        i_b = d * i_m
        t_fr = self.k * self.i0 * math.tanh(w_m / self.w_s)
        tau = self.k * i_m - t_fr
        p_tau = tau * w_m
        if p_tau >= 0.0:
            m, gear = self.ratio * self.eta * tau, (1.0 - self.eta) * p_tau
        else:
            m, gear = self.ratio * tau / self.eta, -p_tau * (1.0 / self.eta - 1.0)
        return {
            "crankTorque": m,
            "motorCurrent": i_m,
            "batteryCurrent": i_b,
            "batteryVoltage": v_oc - self.r_b * i_b,
            "openCircuitVoltage": v_oc,
            "motorSpeed": w_m,
            "rates": np.array(
                [
                    -i_b / self.capacity_c,
                    v_oc * i_b,
                    self.r_b * i_b * i_b,
                    self.r_m * i_m * i_m,
                    t_fr * w_m,
                    gear,
                    m * w,
                ]
            ),
        }

    def set(self, names, values):
        for n, v in zip(names, values):
            self.values[n] = float(v)

    def get(self, names):
        op = self.operating(self.state[0], self.values["crankSpeed"])
        s = self.state
        table = dict(op)
        table.update(
            crankSpeed=self.values["crankSpeed"],
            stateOfCharge=s[0],
            batteryEnergy=s[1],
            batteryLoss=s[2],
            copperLoss=s[3],
            frictionLoss=s[4],
            gearLoss=s[5],
            shaftWork=s[6],
        )
        return [float(table[n]) for n in names]

    def do_step(self, t: float, h: float):
        w = self.values["crankSpeed"]

        def f(y):
            return self.operating(y[0], w)["rates"]

        y = self.state
        k1 = f(y)
        k2 = f(y + 0.5 * h * k1)
        k3 = f(y + 0.5 * h * k2)
        k4 = f(y + h * k3)
        self.state = y + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


# ---------------------------------------------------------------------------------------
# Results


def columns() -> list[str]:
    return (
        ["time"]
        + [f"vehicle.{n}" for n in VEHICLE_OUTPUTS]
        + [f"motor.{n}" for n in MOTOR_OUTPUTS]
    )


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


def library_steady_state(throttle: float = THROTTLE, timeout: float = 300) -> dict:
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
