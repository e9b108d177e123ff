"""The summary of a finished campaign: DIR/report.md (runs, failures, the range of each
metric, the best runs) and plots: a heat map of the settled frequency over the first two
list/grid parameters (averaged over the others) when there are two, and each metric against
each parameter."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

PLOTTED = ["frequency_Hz", "mean_lift_N", "mean_thrust_N", "mean_battery_power_W"]


def _fmt(x) -> str:
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.6g}"


def heat_map(rows: list[dict], px: str, py: str, metric: str, path: Path, target: float | None = None) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    xs = sorted({r[px] for r in rows})
    ys = sorted({r[py] for r in rows})
    grid = np.full((len(ys), len(xs)), np.nan)
    for j, y in enumerate(ys):
        for i, x in enumerate(xs):
            vals = [r[metric] for r in rows if r[px] == x and r[py] == y and r[metric] is not None]
            if vals:
                grid[j, i] = float(np.mean(vals))
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    im = ax.pcolormesh(np.arange(len(xs) + 1), np.arange(len(ys) + 1), grid, shading="flat", cmap="viridis")
    fig.colorbar(im, ax=ax, label=metric)
    if target is not None and np.isfinite(grid).sum() >= 4 and np.nanmin(grid) < target < np.nanmax(grid):
        cs = ax.contour(np.arange(len(xs)) + 0.5, np.arange(len(ys)) + 0.5, grid, levels=[target], colors="w")
        ax.clabel(cs, fmt=f"{target} Hz")
    for j in range(len(ys)):
        for i in range(len(xs)):
            if np.isfinite(grid[j, i]):
                ax.text(i + 0.5, j + 0.5, f"{grid[j, i]:.3f}", ha="center", va="center", color="w", fontsize=8)
    ax.set_xticks(np.arange(len(xs)) + 0.5, [f"{x:.4g}" for x in xs])
    ax.set_yticks(np.arange(len(ys)) + 0.5, [f"{y:.4g}" for y in ys])
    ax.set_xlabel(px)
    ax.set_ylabel(py)
    ax.set_title(f"{metric} (blank: failed or unsettled)")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def scatter(rows: list[dict], params: list[str], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    w, h = 3.6 * len(params), 2.6 * len(PLOTTED)
    fig, axes = plt.subplots(len(PLOTTED), len(params), figsize=(w, h), squeeze=False, sharex="col")
    # Fixed margins [in] instead of tight_layout (which draws the figure once more: ~0.15 s).
    fig.subplots_adjust(left=0.95 / w, right=1 - 0.15 / w, bottom=0.55 / h, top=1 - 0.15 / h, wspace=0.9 / 3.6, hspace=0.35)
    for j, p in enumerate(params):
        for i, m in enumerate(PLOTTED):
            pts = [(r[p], r[m]) for r in rows if r[m] is not None]
            ax = axes[i][j]
            if pts:
                ax.plot(*zip(*pts), "o", ms=3)
            ax.grid(alpha=0.3)
            if i == len(PLOTTED) - 1:
                ax.set_xlabel(p)
            if j == 0:
                ax.set_ylabel(m)
    fig.savefig(path, dpi=80)
    plt.close(fig)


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
    from .campaign import METRICS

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
        heat_map(rows, grids[0], grids[1], "frequency_Hz", out / "frequency_heatmap.png", target=3.5)
        lines += ["", "![settled frequency](frequency_heatmap.png)"]
    scatter(rows, params, out / "metrics.png")
    lines += ["", "![metrics against each parameter](metrics.png)", ""]
    (out / "report.md").write_text("\n".join(lines))
