"""The campaign report's two plots as SVG, written directly: each metric against each
parameter (a grid of scatter panels) and a heat map of one metric over two parameters.

No plotting library: importing and drawing with matplotlib took 1.7-2.0 s of a campaign's
2.6 s fixed cost (bench_campaign, loaded 2-core box); these take milliseconds. Coordinates are
SVG pixels, y downwards.
"""

from __future__ import annotations

import math
from pathlib import Path
from xml.sax.saxutils import escape

#: viridis at 0, 0.1, ..., 1 (matplotlib's colour map), interpolated linearly between.
VIRIDIS = ["#440154", "#482475", "#414487", "#355f8d", "#2a788e", "#21918c", "#22a884", "#44bf70", "#7ad151",
           "#bddf26", "#fde725"]
BLANK = "#d9d9d9"
FONT = 'font-family="DejaVu Sans, Arial, sans-serif"'


def fmt(x: float) -> str:
    s = f"{x:.4g}"
    return "0" if s == "-0" else s


def ticks(lo: float, hi: float, n: int = 5) -> list[float]:
    """About n round ticks (1, 2, 2.5, 5 x 10^k apart) inside [lo, hi]."""
    if not hi > lo:
        return [lo]
    raw = (hi - lo) / n
    mag = 10 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 2.5, 5, 10) if (hi - lo) / (m * mag) <= n)
    first = math.ceil(lo / step - 1e-9)
    out = []
    k = first
    while k * step <= hi + 1e-9 * step:
        out.append(k * step)
        k += 1
    return out


def padded(values: list[float]) -> tuple[float, float]:
    """The range of `values` widened by 5 % each side (1 either side of a single value 0)."""
    lo, hi = min(values), max(values)
    if hi == lo:
        d = abs(lo) * 0.05 or 1.0
        return lo - d, hi + d
    d = 0.05 * (hi - lo)
    return lo - d, hi + d


def colour(u: float) -> str:
    """viridis at u in [0, 1]."""
    u = min(1.0, max(0.0, u)) * (len(VIRIDIS) - 1)
    i = min(int(u), len(VIRIDIS) - 2)
    f = u - i
    a, b = (tuple(int(c[k:k + 2], 16) for k in (1, 3, 5)) for c in VIRIDIS[i:i + 2])
    return "#" + "".join(f"{round(x + f * (y - x)):02x}" for x, y in zip(a, b))


class Svg:
    def __init__(self, width: float, height: float):
        self.width, self.height = width, height
        self.items: list[str] = []

    def add(self, item: str) -> None:
        self.items.append(item)

    def line(self, x1, y1, x2, y2, stroke="#000", width=1.0, extra="") -> None:
        self.add(f'<line x1="{x1:.1f}" y1="{y1:.1f}" x2="{x2:.1f}" y2="{y2:.1f}" stroke="{stroke}" stroke-width="{width}" {extra}/>')

    def rect(self, x, y, w, h, fill="none", stroke="none") -> None:
        self.add(f'<rect x="{x:.1f}" y="{y:.1f}" width="{w:.1f}" height="{h:.1f}" fill="{fill}" stroke="{stroke}"/>')

    def text(self, x, y, s: str, size=11, anchor="middle", fill="#000", rotate=False) -> None:
        rot = f' transform="rotate(-90 {x:.1f} {y:.1f})"' if rotate else ""
        self.add(f'<text x="{x:.1f}" y="{y:.1f}" font-size="{size}" text-anchor="{anchor}" fill="{fill}" {FONT}{rot}>'
                 f"{escape(s)}</text>")

    def write(self, path: Path) -> None:
        head = (f'<svg xmlns="http://www.w3.org/2000/svg" width="{self.width:.0f}" height="{self.height:.0f}" '
                f'viewBox="0 0 {self.width:.0f} {self.height:.0f}">\n<rect width="100%" height="100%" fill="#fff"/>\n')
        Path(path).write_text(head + "\n".join(self.items) + "\n</svg>\n")


def _panel(svg: Svg, x0, y0, w, h, pts, xr, xlabel: str | None, ylabel: str | None) -> None:
    """One scatter panel with its frame at (x0, y0), w x h, x range xr."""
    svg.rect(x0, y0, w, h, stroke="#000")
    sx = lambda x: x0 + (x - xr[0]) / (xr[1] - xr[0]) * w  # noqa: E731
    for t in ticks(*xr):
        svg.line(sx(t), y0, sx(t), y0 + h, stroke="#000", width=0.3, extra='stroke-opacity="0.3"')
        svg.line(sx(t), y0 + h, sx(t), y0 + h + 4)
        if xlabel is not None:
            svg.text(sx(t), y0 + h + 16, fmt(t), size=10)
    if xlabel is not None:
        svg.text(x0 + w / 2, y0 + h + 32, xlabel)
    if ylabel is not None:
        svg.text(x0 - 52, y0 + h / 2, ylabel, rotate=True)
    if not pts:
        svg.text(x0 + w / 2, y0 + h / 2, "no values", size=10, fill="#777")
        return
    yr = padded([y for _, y in pts])
    sy = lambda y: y0 + h - (y - yr[0]) / (yr[1] - yr[0]) * h  # noqa: E731
    for t in ticks(*yr):
        svg.line(x0, sy(t), x0 + w, sy(t), stroke="#000", width=0.3, extra='stroke-opacity="0.3"')
        svg.line(x0 - 4, sy(t), x0, sy(t))
        svg.text(x0 - 6, sy(t) + 3.5, fmt(t), size=10, anchor="end")
    for x, y in pts:
        svg.add(f'<circle cx="{sx(x):.1f}" cy="{sy(y):.1f}" r="3" fill="#1f77b4"/>')


def scatter(rows: list[dict], params: list[str], metrics: list[str], path: Path) -> None:
    """Each metric (a row of panels) against each parameter (a column); null values left out."""
    w, h, left, bottom, gap = 250.0, 160.0, 80.0, 45.0, 22.0
    svg = Svg(left + len(params) * (w + left) - left + 15, 12 + len(metrics) * (h + gap) - gap + bottom)
    for j, p in enumerate(params):
        xr = padded([r[p] for r in rows])
        for i, m in enumerate(metrics):
            pts = [(r[p], r[m]) for r in rows if r[m] is not None and math.isfinite(r[m])]
            _panel(svg, left + j * (w + left), 12 + i * (h + gap), w, h, pts, xr,
                   p if i == len(metrics) - 1 else None, m if j == 0 else None)
    svg.write(path)


def heat_map(rows: list[dict], px: str, py: str, metric: str, path: Path, target: float | None = None) -> None:
    """The mean of `metric` per (px, py) cell (over the other parameters), its value written in
    the cell, blank where no run gave one; a white line between cells on either side of `target`."""
    xs, ys = sorted({r[px] for r in rows}), sorted({r[py] for r in rows})
    grid = [[None] * len(xs) for _ in ys]
    for j, y in enumerate(ys):
        for i, x in enumerate(xs):
            vals = [r[metric] for r in rows if r[px] == x and r[py] == y and r[metric] is not None and math.isfinite(r[metric])]
            if vals:
                grid[j][i] = sum(vals) / len(vals)
    finite = [v for row in grid for v in row if v is not None]
    lo, hi = (min(finite), max(finite)) if finite else (0.0, 1.0)
    cw, ch, left, top = max(40.0, 420.0 / len(xs)), max(28.0, 300.0 / len(ys)), 80.0, 34.0
    gw, gh = cw * len(xs), ch * len(ys)
    svg = Svg(left + gw + 110, top + gh + 50)
    title = f"{metric} (blank: failed or unsettled)"
    if target is not None and finite and lo < target < hi:
        title += f"; white line: {fmt(target)}"
    svg.text(left + gw / 2, 20, title, size=12)
    for j in range(len(ys)):
        for i in range(len(xs)):
            v = grid[j][i]
            x, y = left + i * cw, top + gh - (j + 1) * ch  # the first y value at the bottom
            u = (v - lo) / (hi - lo) if v is not None and hi > lo else 0.5
            svg.rect(x, y, cw, ch, fill=BLANK if v is None else colour(u))
            if v is not None:
                svg.text(x + cw / 2, y + ch / 2 + 3.5, f"{v:.3f}", size=9, fill="#fff" if u < 0.6 else "#000")
    if target is not None and finite and lo < target < hi:
        side = lambda v: None if v is None else v > target  # noqa: E731
        for j in range(len(ys)):
            for i in range(len(xs)):
                a = side(grid[j][i])
                if i + 1 < len(xs) and a is not None and side(grid[j][i + 1]) not in (None, a):
                    x = left + (i + 1) * cw
                    svg.line(x, top + gh - (j + 1) * ch, x, top + gh - j * ch, stroke="#fff", width=3)
                if j + 1 < len(ys) and a is not None and side(grid[j + 1][i]) not in (None, a):
                    y = top + gh - (j + 1) * ch
                    svg.line(left + i * cw, y, left + (i + 1) * cw, y, stroke="#fff", width=3)
    svg.rect(left, top, gw, gh, stroke="#000")
    for i, x in enumerate(xs):
        svg.text(left + (i + 0.5) * cw, top + gh + 15, fmt(x), size=10)
    for j, y in enumerate(ys):
        svg.text(left - 6, top + gh - (j + 0.5) * ch + 3.5, fmt(y), size=10, anchor="end")
    svg.text(left + gw / 2, top + gh + 34, px)
    svg.text(left - 58, top + gh / 2, py, rotate=True)
    # The colour bar: lo at the bottom, hi at the top.
    bx, n = left + gw + 20, 40
    for k in range(n):
        svg.rect(bx, top + gh - (k + 1) * gh / n, 16, gh / n + 0.5, fill=colour((k + 0.5) / n))
    svg.rect(bx, top, 16, gh, stroke="#000")
    svg.text(bx + 20, top + gh, fmt(lo), size=10, anchor="start")
    svg.text(bx + 20, top + 10, fmt(hi), size=10, anchor="start")
    svg.write(path)
