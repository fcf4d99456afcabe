"""Draws docs/cost_per_collision.png from docs/scale.csv: CPU time per collision
against N for libgranular and the 2D port of Smallenburg's cell-list EDMD
(docs/performance.md, "Against a peer code").

    python3 docs/plot_scale.py        # needs matplotlib
"""

import csv
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

here = pathlib.Path(__file__).parent
rows = list(csv.DictReader(line for line in open(here / "scale.csv") if not line.startswith("#")))

fig, ax = plt.subplots(figsize=(7.5, 5), dpi=120)
styles = [
    ("libgranular_ns", "libgranular", "C0", "-"),
    ("peer_ns", "Smallenburg cell-list EDMD, 2D port", "C3", "--"),
    ("peer_huge_ns", "the port on 2 MB pages", "C1", ":"),
]
for law, marker in [("elastic", "o"), ("r=0.8", "s")]:
    sel = [r for r in rows if r["law"] == law]
    n = [float(r["n"]) for r in sel]
    for key, name, colour, line in styles:
        ax.plot(n, [float(r[key]) for r in sel], line, marker=marker, color=colour,
                label=f"{name}, {'elastic' if law == 'elastic' else 'r = 0.8'}")
ax.set_xscale("log")
ax.set_yscale("log")
ax.set_xlabel("disks N (ρ* = 0.25)")
ax.set_ylabel("CPU time per collision (ns)")
ax.set_title("Cost per collision against N (2-core Xeon, 2026-12-17)")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=7.5, loc="upper left")
fig.tight_layout()
fig.savefig(here / "cost_per_collision.png")
