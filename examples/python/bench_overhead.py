"""What the Python layer costs, as a table (a benchmark, not a test).

    python examples/python/bench_overhead.py            # 9 pairs, N = 10^4, 10^6 collisions
    python examples/python/bench_overhead.py --pairs 5

1. advance_collisions(10**6) from Python against the same call in Rust
   (examples/python_overhead.rs, built here with `cargo build --release`): the same
   scene, pairs run alternately so that the machine's load hits both alike; the
   table gives each side's median and the median of the paired ratios, and checks
   that both ended in the same state hash.
2. Copying the positions of N = 10^6 disks into a numpy array (Simulation.positions)
   against the Rust API's positions() alone: medians of 21 reads.
"""

import argparse
import pathlib
import statistics
import subprocess
import time

import granular

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXE = ROOT / "target" / "release" / "examples" / "python_overhead"


def rust(*args):
    return subprocess.run([str(EXE), *map(str, args)], check=True, capture_output=True,
                          text=True).stdout.split()


def python_advance(n, collisions):
    sim = granular.Simulation(granular.Scene.lattice(n, 0.25, seed=2007, thermalise=2.0))
    start = time.perf_counter()
    outcome = sim.advance_collisions(collisions)
    seconds = time.perf_counter() - start
    assert outcome.reached
    return seconds, f"{sim.state_hash:016x}"


def main():
    ap = argparse.ArgumentParser(description="the Python package's overhead")
    ap.add_argument("--pairs", type=int, default=9)
    ap.add_argument("--n", type=int, default=10_000)
    ap.add_argument("--collisions", type=int, default=10**6)
    args = ap.parse_args()
    subprocess.run(["cargo", "build", "--quiet", "--release", "--example", "python_overhead"],
                   cwd=ROOT, check=True)
    py, rs, ratios = [], [], []
    for _ in range(args.pairs):
        r_seconds, r_hash = rust("advance", args.n, args.collisions)
        p_seconds, p_hash = python_advance(args.n, args.collisions)
        assert p_hash == r_hash, "Python and Rust ended in different states"
        rs.append(float(r_seconds))
        py.append(p_seconds)
        ratios.append(p_seconds / float(r_seconds))
    n_big = 10**6
    big = granular.Simulation(granular.Scene.lattice(n_big, 0.25))
    copies = []
    for _ in range(21):
        start = time.perf_counter()
        p = big.positions
        copies.append(time.perf_counter() - start)
        del p
    rust_copy = float(rust("positions", n_big, 21)[0])
    med = statistics.median
    print(f"{'measurement':<46} {'Rust':>10} {'Python':>10} {'Python/Rust':>12}")
    print(f"{f'advance_collisions({args.collisions}), N = {args.n} [s]':<46} "
          f"{med(rs):>10.4f} {med(py):>10.4f} {med(ratios):>12.4f}")
    print(f"{f'  paired ratios, min .. max ({args.pairs} pairs)':<46} {'':>10} {'':>10} "
          f"{min(ratios):>6.4f}..{max(ratios):.4f}")
    print(f"{f'positions, N = {n_big} [ms]':<46} {1e3 * rust_copy:>10.2f} "
          f"{1e3 * med(copies):>10.2f} {med(copies) / rust_copy:>12.3f}")


if __name__ == "__main__":
    main()
