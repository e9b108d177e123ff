"""The summary of a finished campaign: DIR/report.md (runs, failures, the range of each
metric, the best runs) and plots (SVG, cosim/campaign_plots.py): a heat map of the settled
frequency over the first two list/grid parameters (averaged over the others) when there are
two, and each metric against each parameter."""

from __future__ import annotations

import math
from pathlib import Path

from .campaign_metrics import METRICS
from .campaign_plots import heat_map, scatter

PLOTTED = ["frequency_Hz", "mean_lift_N", "mean_thrust_N", "mean_battery_power_W"]


def _fmt(x) -> str:
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.6g}"


def write(out: Path, rows: list[dict], spec, summary: dict) -> None:
    params = [p.name for p in spec.parameters]
    grids = [p.name for p in spec.parameters if p.kind != "uniform"]
    ok = [r for r in rows if r["status"] == "ok"]
    lines = [
        "# Campaign report",
        "",
        f"System `{spec.system_path.name}`, {spec.scheme} master, step {spec.step} s, stop time {spec.stop_time} s, "
        f"settled values over the final {spec.window} s.",
        "",
        f"Runs: {len(rows)}; ok {len(ok)}, unsettled {sum(r['status'] == 'unsettled' for r in rows)}, "
        f"failed {sum(r['status'] == 'failed' for r in rows)}. This invocation: {summary['computed']} computed "
        f"({summary['engine']}), {summary['already_done']} already done.",
        "",
        "| parameter | how | values |",
        "|---|---|---|",
    ]
    for p in spec.parameters:
        what = f"[{p.bounds[0]:.6g}, {p.bounds[1]:.6g}], {spec.method}, {spec.samples} samples, seed {spec.seed}" \
            if p.kind == "uniform" else ", ".join(f"{v:.6g}" for v in p.values)
        lines.append(f"| `{p.name}` | {p.kind} | {what} |")
    lines += ["", "| metric | min | max |", "|---|---|---|"]
    for m in METRICS:
        vals = [r[m] for r in rows if r[m] is not None]
        lines.append(f"| `{m}` | {_fmt(min(vals)) if vals else '-'} | {_fmt(max(vals)) if vals else '-'} |")
    failed = [r for r in rows if r["status"] == "failed"]
    if failed:
        lines += ["", "Failed runs:", ""]
        lines += [f"- run {r['run_id']} ({', '.join(f'{p} = {r[p]:.6g}' for p in params)}): {r['error']}" for r in failed[:20]]
    if ok:
        best = sorted(ok, key=lambda r: abs(r["frequency_Hz"] - 3.5))[:5]
        lines += ["", "Closest to 3.5 Hz:", "", "| run | " + " | ".join(params) + " | f [Hz] | lift [N] | thrust [N] | battery power [W] |",
                  "|---" * (len(params) + 5) + "|"]
        for r in best:
            lines.append(f"| {r['run_id']} | " + " | ".join(_fmt(r[p]) for p in params)
                         + f" | {_fmt(r['frequency_Hz'])} | {_fmt(r['mean_lift_N'])} | {_fmt(r['mean_thrust_N'])} | {_fmt(r['mean_battery_power_W'])} |")
    if len(grids) >= 2:
        heat_map(rows, grids[0], grids[1], "frequency_Hz", out / "frequency_heatmap.svg", target=3.5)
        lines += ["", "![settled frequency](frequency_heatmap.svg)"]
    scatter(rows, params, PLOTTED, out / "metrics.svg")
    lines += ["", "![metrics against each parameter](metrics.svg)", ""]
    (out / "report.md").write_text("\n".join(lines))
