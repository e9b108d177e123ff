"""Simulates the FMU's default experiment through fmpy and writes results.csv and a plot."""

import sys
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fmpy import simulate_fmu, read_model_description  # noqa: E402
from fmpy.util import write_csv  # noqa: E402


def main(fmu, out_dir):
    out = pathlib.Path(out_dir)
    md = read_model_description(fmu)
    exp = md.defaultExperiment
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    torque = next(v.start for v in md.modelVariables if v.name == "crankTorque")
    r = simulate_fmu(fmu, output=outputs, output_interval=float(exp.stepSize))
    write_csv(str(out / "results.csv"), r)

    t = r["time"]
    fig, ax = plt.subplots(5, 1, sharex=True, figsize=(9, 12))
    ax[0].plot(t, np.degrees(r["crankAngle"]))
    ax[0].set_ylabel("crank angle [deg]")
    ax[1].plot(t, r["crankSpeed"] * 60 / (2 * np.pi))
    ax[1].set_ylabel("crank speed [rpm]")
    ax[2].plot(t, np.degrees(r["flapAngleRight"]), label="right")
    ax[2].plot(t, np.degrees(r["flapAngleLeft"]), label="left")
    ax[2].set_ylabel("flap angle [deg]")
    ax[2].legend()
    ax[3].plot(t, r["lift"], label="lift")
    ax[3].plot(t, r["thrust"], label="thrust")
    ax[3].set_ylabel("force [N]")
    ax[3].legend()
    for name in ["loadTorque", "inertiaTorque", "aeroTorque", "gravityTorque", "springTorque"]:
        ax[4].plot(t, r[name], label=name)
    ax[4].set_ylabel("torque at crank [N m]")
    ax[4].set_xlabel("time [s]")
    ax[4].legend(fontsize="small")
    fig.suptitle(f"FlappingWing default experiment ({float(exp.startTime)} to {float(exp.stopTime)} s, "
                 f"step {float(exp.stepSize)} s, crankTorque = {torque} N m)")
    fig.tight_layout()
    fig.savefig(out / "results.png", dpi=100)
    print(f"wrote {out / 'results.csv'} and {out / 'results.png'}")


if __name__ == "__main__":
    main(*sys.argv[1:3])
