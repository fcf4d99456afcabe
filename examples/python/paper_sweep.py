"""The paper's Fig. 1 study at small N, from Python: the collision number N_col(t)
for r_M in {1, 0.95, 0.9, 0.8, 0.7, 0.6, 0.51} from one thermalised start, once
with the TC model off (a collapse is reported and that run stops) and once at
t_c = 1e-6, and the cooling E/E0 against Haff's law (Chrzanowska, Traczuk &
Fornal 2007; the full-size study is `cargo run --release`).

    python examples/python/paper_sweep.py                 # N = 2000, table on stdout
    python examples/python/paper_sweep.py --plot fig1.png # and the figure (matplotlib)

The notebook paper.ipynb beside this file imports these functions.
"""

import argparse
import sys
import time

import numpy as np

import granular
from granular import observe

R_M = (1.0, 0.95, 0.9, 0.8, 0.7, 0.6, 0.51)


def thermalised_start(n=2000, rho=0.25, seed=2007, thermalise=20.0):
    """The paper's start at N disks: a square array in the unit box, kT = 1,
    ``thermalise`` elastic collisions per particle. Returned as checkpoint bytes,
    so every run starts from the same bits."""
    scene = granular.Scene.lattice(n, rho, seed=seed, thermalise=thermalise)
    return granular.Simulation(scene).checkpoint()


def run(start, r_m, tc, t_end=1.0, max_collisions=200_000, samples=60):
    """One Fig. 1 curve: restores ``start``, sets r_M (and the TC model's t_c),
    and samples (t, N_col, E/E0) at log-spaced times up to ``t_end``; a collapse
    ends the run, and so does the first sample past ``max_collisions``. Returns
    the samples, how the run ended (words) and the simulation."""
    sim = granular.Simulation.restore(start)
    law = granular.Restitution.elastic() if r_m == 1.0 else granular.Restitution.momentum_exchange(r_m)
    sim.set_restitution(law, tc)
    e0 = sim.initial_energy
    rows = [(0.0, 0, 1.0)]
    outcome = None
    for t in np.geomspace(t_end * 1e-4, t_end, samples):
        outcome = sim.advance_to(float(t))
        if outcome.kind != "reached":
            break
        rows.append((sim.time, sim.collisions, sim.kinetic_energy / e0))
        if sim.collisions >= max_collisions:
            break
    if outcome.kind == "collapse":
        c = outcome.collapse
        why = f"inelastic collapse at t = {c.time:.6e} (disks {c.disks[0]} and {c.disks[1]})"
    elif outcome.kind == "reached":
        why = "reached its time limit" if sim.time == t_end else "reached its collision cap"
    else:
        why = outcome.kind
    return np.array(rows), why, sim


def haff(r, tau_c):
    """Haff's law for a homogeneous gas in collisions per particle tau_c:
    E/E0 = exp(-(1 - r^2) tau_c / 2) (docs/physics.md)."""
    return np.exp(-(1.0 - r * r) * np.asarray(tau_c) / 2.0)


def sweep(n=2000, t_end=1.0, max_collisions=200_000, seed=2007):
    """Every (r_M, t_c) run: a dict keyed by (r_M, t_c) of ``run``'s results."""
    start = thermalised_start(n, seed=seed)
    return {
        (r_m, tc): run(start, r_m, tc, t_end, max_collisions)
        for tc in (0.0, 1e-6)
        for r_m in R_M
    }


def table(results):
    lines = []
    for (r_m, tc), (rows, why, sim) in results.items():
        lines.append(
            f"r_M = {r_m:<5g} t_c = {tc:<6g} {sim.collisions:>8d} collisions  "
            f"t = {sim.time:<9.4f} E/E0 = {sim.kinetic_energy / sim.initial_energy:.3e}  "
            f"{why}"
        )
    return "\n".join(lines)


def plot(results, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b, c) = plt.subplots(1, 3, figsize=(15, 4.5))
    for (r_m, tc), (rows, _, _) in results.items():
        if len(rows) > 1:
            a.loglog(rows[1:, 0], rows[1:, 1], ("-" if tc else "--"), label=f"r_M={r_m:g}, t_c={tc:g}")
    a.set(xlabel="t", ylabel="N_col", title="Fig. 1: collision number")
    a.legend(fontsize=6, ncol=2)
    rows, _, sim = results[(0.9, 0.0)]
    tau_c = 2.0 * rows[:, 1] / sim.n
    b.semilogy(tau_c, rows[:, 2], "o-", ms=3, label="r_M = 0.9")
    b.semilogy(tau_c, haff(0.8, tau_c), "k--", label="Haff, r = 0.8")
    b.set(xlabel="collisions per particle", ylabel="E/E0", title="cooling")
    b.legend()
    p = sim.positions
    clusters = observe.clusters(sim)
    sizes = clusters.sizes[clusters.labels]
    sigma = float(sim.diameters[0])
    c.scatter(p[:, 0], p[:, 1], s=(72 * sigma * 4.5) ** 2 / 1.3, c=np.log(sizes), cmap="viridis")
    c.set(aspect="equal", xlim=(0, 1), ylim=(0, 1), title=f"r_M = 0.9 at t = {sim.time:.3f}")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    return fig


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, default=2000, help="disks (default 2000)")
    ap.add_argument("--t-end", type=float, default=1.0, help="end time of each run (default 1)")
    ap.add_argument("--max-collisions", type=int, default=200_000, help="cap per run (default 200000)")
    ap.add_argument("--seed", type=int, default=2007)
    ap.add_argument("--plot", metavar="PNG", help="write the figure (needs matplotlib)")
    args = ap.parse_args(argv)
    begin = time.perf_counter()
    results = sweep(args.n, args.t_end, args.max_collisions, args.seed)
    print(f"Fig. 1 runs, N = {args.n}:")
    print(table(results))
    if args.plot:
        plot(results, args.plot)
        print(f"figure in {args.plot}")
    print(f"total {time.perf_counter() - begin:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
