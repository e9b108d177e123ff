"""The spanwise lift over one flapping cycle, through the FMI 3.0 FMU (its strip arrays):
docs/figures/spanwise_lift.png.

    .venv/bin/python scripts/spanwise_figure.py [--fmu target/fmu/fmi3/FlappingWing.fmu]
                                                [--strips 40] [--out docs/figures/spanwise_lift.png]

The crank turns at the prescribed 3.5 Hz (the paper's analysis); `strips` is set in
Configuration Mode; after every 1 ms doStep of one revolution the right wing's
`stripLiftRight` (N per strip) is read and divided by the strip width, giving the lift per
metre of span along the wing, shown against the crank angle. A second panel checks the sum
of the strips against `liftRight` at every step.
"""

import argparse
import math
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Slave

ROOT = Path(__file__).resolve().parent.parent


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmu", default=str(ROOT / "target/fmu/fmi3/FlappingWing.fmu"))
    ap.add_argument("--strips", type=int, default=40)
    ap.add_argument("--out", default=str(ROOT / "docs/figures/spanwise_lift.png"))
    a = ap.parse_args()
    md = read_model_description(a.fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU3Slave(guid=md.guid, unzipDirectory=extract(a.fmu), modelIdentifier="FlappingWing",
                  instanceName="spanwise")
    s.instantiate()
    s.enterConfigurationMode()
    s.setUInt64([vr["strips"]], [a.strips])
    s.exitConfigurationMode()
    s.setBoolean([vr["prescribedSpeed"]], [True])
    s.enterInitializationMode(startTime=0.0)
    s.exitInitializationMode()
    (f,) = s.getFloat64([vr["flappingFrequency"]])
    (span,) = s.getFloat64([vr["wingLength"]])
    h = 1e-3
    n = int(round(1.0 / f / h))
    y = np.array(s.getFloat64([vr["stripSpan"]], nValues=a.strips))
    dy = span / a.strips
    angle, rows, totals, sums = [], [], [], []
    t = 0.0
    for k in range(n):
        s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t = (k + 1) * h
        lift = np.array(s.getFloat64([vr["stripLiftRight"]], nValues=a.strips))
        (total, theta) = s.getFloat64([vr["liftRight"], vr["crankAngle"]])
        rows.append(lift / dy)
        sums.append(lift.sum())
        totals.append(total)
        angle.append(math.degrees(theta))
    s.terminate()
    s.freeInstance()
    rows, sums, totals = np.array(rows), np.array(sums), np.array(totals)
    worst = np.max(np.abs(sums - totals))

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, bx) = plt.subplots(2, 1, figsize=(8, 7), height_ratios=[3, 1], sharex=True)
    lim = np.max(np.abs(rows))
    im = ax.pcolormesh(angle, y * 1e3, rows.T, cmap="RdBu_r", vmin=-lim, vmax=lim,
                       shading="nearest")
    ax.set_ylabel("span station y [mm]")
    ax.set_title(f"Right wing: lift per metre of span over one revolution\n"
                 f"({a.strips} strips, prescribed {f:g} Hz, the FMI 3.0 FMU's stripLiftRight)",
                 fontsize=10)
    fig.colorbar(im, ax=[ax, bx], label="lift per span [N/m]")
    bx.plot(angle, totals, label="liftRight")
    bx.plot(angle, sums, "--", label="sum of stripLiftRight")
    bx.set_xlabel("crank angle [deg]")
    bx.set_ylabel("lift [N]")
    bx.legend(loc="upper right", fontsize=8)
    bx.text(0.01, 0.05, f"max |sum - liftRight| = {worst:.1e} N", transform=bx.transAxes,
            fontsize=8)
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}: {n} steps, max |sum of strips - liftRight| = {worst:.2e} N")


if __name__ == "__main__":
    main()
