"""A fixed-step co-simulation master in fmpy: DcMotorDrive.crankTorque -> FlappingWing.crankTorque,
FlappingWing.crankSpeed -> DcMotorDrive.crankSpeed, from rest, for 5 s.

    python cosim/fmpy_master.py [--scheme gauss-seidel|jacobi] [--throttle 0.843] [--out DIR]

Schemes, at each communication point t_k = k h:
- gauss-seidel (default): read the vehicle's crank speed w_k, give it to the motor, read the
  motor's torque M(w_k), give it to the vehicle, then step both over [t_k, t_k + h].
- jacobi: read both outputs first, then set both inputs and step: the vehicle gets the torque
  the motor computed with the previous crank speed. This is libcosim's fixed-step algorithm
  (step all, then transfer), so it reproduces `libcosim_run.py` to rounding.

Writes `<out>/fmpy.csv`, `<out>/fmpy.json` (analysis, see common.analyse) and `<out>/fmpy.png`.
`--stand-in-motor` replaces the motor FMU by a Python transcription of the motor crate, for dry
runs of the master before DcMotorDrive.fmu exists; the delivered runs use the FMU.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common  # noqa: E402


class FmuSlave:
    """An FMU2Slave with name-based get/set."""

    def __init__(self, path: Path, instance: str):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.unzip = extract(str(path))
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzip,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance,
        )
        self.fmu.instantiate()

    def has(self, name: str) -> bool:
        return name in self.vr

    def set(self, names, values):
        self.fmu.setReal([self.vr[n] for n in names], [float(v) for v in values])

    def get(self, names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def do_step(self, t: float, h: float):
        status = self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        if status not in (0, None):
            raise RuntimeError(f"doStep returned status {status} at t = {t}")

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.unzip, ignore_errors=True)


def run(
    throttle: float = common.THROTTLE,
    t_end: float = common.T_END,
    h: float = common.STEP,
    scheme: str = "gauss-seidel",
    vehicle_fmu: Path = common.VEHICLE_FMU,
    motor_fmu: Path | None = common.MOTOR_FMU,
    drive_inertia: float | None = None,
) -> tuple[dict[str, np.ndarray], dict]:
    """Runs the coupled co-simulation; returns the recorded table and run information.
    `motor_fmu=None` uses the Python stand-in motor."""
    if scheme not in ("gauss-seidel", "jacobi"):
        raise ValueError(f"scheme must be gauss-seidel or jacobi, got {scheme!r}")
    wall0 = time.perf_counter()
    vehicle = FmuSlave(vehicle_fmu, "vehicle")
    if motor_fmu is None:
        motor = common.StandInMotor(throttle)
        inertia, inertia_source = common.reflected_inertia_default(), "stand-in motor (crate defaults)"
    else:
        motor = FmuSlave(motor_fmu, "motor")
        inertia, inertia_source = common.motor_inertia_from_description(motor.md)
    if drive_inertia is not None:
        inertia, inertia_source = drive_inertia, "given"

    v_out = [n for n in common.VEHICLE_OUTPUTS if vehicle.has(n)]
    integrated_here = [n for n in ("crankWork", "aeroWork") if n not in v_out]
    m_out = common.MOTOR_OUTPUTS

    for s in (vehicle, motor):
        if isinstance(s, FmuSlave):
            s.fmu.setupExperiment(startTime=0.0, stopTime=t_end)
            s.fmu.enterInitializationMode()
    vehicle.set(["crankSpeedStart", "driveInertia"], [0.0, inertia])
    motor.set(["throttle", "crankSpeed"], [throttle, 0.0])
    for s in (vehicle, motor):
        if isinstance(s, FmuSlave):
            s.fmu.exitInitializationMode()

    n = int(round(t_end / h))
    rec_v = np.empty((n + 1, len(v_out)))
    rec_m = np.empty((n + 1, len(m_out)))
    t_loop = time.perf_counter()
    for k in range(n + 1):
        t = k * h
        if scheme == "gauss-seidel":
            (w,) = vehicle.get(["crankSpeed"])
            motor.set(["crankSpeed"], [w])
            (m,) = motor.get(["crankTorque"])
            vehicle.set(["crankTorque"], [m])
        else:
            (w,) = vehicle.get(["crankSpeed"])
            (m,) = motor.get(["crankTorque"])
            motor.set(["crankSpeed"], [w])
            vehicle.set(["crankTorque"], [m])
        rec_v[k] = vehicle.get(v_out)
        rec_m[k] = motor.get(m_out)
        if k < n:
            vehicle.do_step(t, h)
            motor.do_step(t, h)
    loop_wall = time.perf_counter() - t_loop
    for s in (vehicle, motor):
        if isinstance(s, FmuSlave):
            s.close()

    table = {"time": np.arange(n + 1) * h}
    for j, name in enumerate(v_out):
        table[f"vehicle.{name}"] = rec_v[:, j]
    for j, name in enumerate(m_out):
        table[f"motor.{name}"] = rec_m[:, j]
    # A vehicle FMU without the work outputs (before the FMI rework): trapezoids, flagged.
    tt = table["time"]
    for name, integrand in (
        ("crankWork", table["vehicle.crankTorque"] * table["vehicle.crankSpeed"]),
        ("aeroWork", table.get("vehicle.aeroPower")),
    ):
        if name in integrated_here:
            c = np.zeros_like(tt)
            c[1:] = np.cumsum(0.5 * (integrand[1:] + integrand[:-1]) * np.diff(tt))
            table[f"vehicle.{name}"] = c
    info = {
        "master": "fmpy " + __import__("fmpy").__version__,
        "scheme": scheme,
        "step_s": h,
        "t_end_s": t_end,
        "throttle": throttle,
        "drive_inertia_kg_m2": inertia,
        "drive_inertia_source": inertia_source,
        "motor": "stand-in (Python transcription of dc-motor-drive)" if motor_fmu is None else str(motor_fmu),
        "vehicle": str(vehicle_fmu),
        "work_outputs_integrated_by_master": integrated_here,
        "wall_time_loop_s": loop_wall,
        "wall_time_total_s": time.perf_counter() - wall0,
    }
    return table, info


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--throttle", type=float, default=common.THROTTLE)
    ap.add_argument("--t-end", type=float, default=common.T_END)
    ap.add_argument("--step", type=float, default=common.STEP)
    ap.add_argument("--scheme", choices=["gauss-seidel", "jacobi"], default="gauss-seidel")
    ap.add_argument("--vehicle-fmu", type=Path, default=common.VEHICLE_FMU)
    ap.add_argument("--motor-fmu", type=Path, default=common.MOTOR_FMU)
    ap.add_argument("--stand-in-motor", action="store_true", help="dry run with the Python motor")
    ap.add_argument("--window", type=float, default=common.WINDOW)
    ap.add_argument("--steady-json", type=Path, help="`flapping-design drive` JSON for the plot's f*")
    ap.add_argument("--out", type=Path, default=common.ROOT / "out" / "cosim")
    a = ap.parse_args(argv)
    if not a.stand_in_motor and not a.motor_fmu.exists():
        sys.exit(f"{a.motor_fmu} does not exist (build it with `cargo run --release -p packaging`), "
                 "or pass --stand-in-motor for a dry run")
    table, info = run(a.throttle, a.t_end, a.step, a.scheme, a.vehicle_fmu,
                      None if a.stand_in_motor else a.motor_fmu)
    result = {"run": info, **common.analyse(table, min(a.window, a.t_end))}
    a.out.mkdir(parents=True, exist_ok=True)
    tag = "fmpy" if a.scheme == "gauss-seidel" else "fmpy_jacobi"
    common.write_csv(a.out / f"{tag}.csv", table)
    (a.out / f"{tag}.json").write_text(json.dumps(result, indent=2) + "\n")
    f_star = None
    if a.steady_json and a.steady_json.exists():
        f_star = json.loads(a.steady_json.read_text())["steady_state"]["frequency_Hz"]
    common.plot(table, a.out / f"{tag}.png", f"fmpy master ({a.scheme}, h = {a.step} s): spin-up from rest", f_star)
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
