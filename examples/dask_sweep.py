#!/usr/bin/env python3
"""The certified optimal tolerance cost over a grid of two design dimensions, on Dask.

Each grid point is one design (the base design with the two dimensions set), evaluated on
a Dask worker: its certified optimal cost over the reachable nodes of the task section
(``fullcircle.allocate(..., method="optimum")``, the number ``allocate --method optimum
--json`` prints, full precision) and whether it is feasible (every node reachable, every β
within its limits). Writes ``DIR/sweep.csv`` and a heat map ``DIR/sweep.png``.

    python examples/dask_sweep.py --out sweep                 # a local cluster
    python examples/dask_sweep.py --scheduler tcp://host:8786 --steps 101 --out sweep

One evaluation costs about a millisecond of one core on the default 36x21 grid, so a
101 x 101 sweep is ~10 s of CPU; docs/python.md says how it scales to a cluster.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import sys
import time

DEFAULT_DIMS = "chain12.active_length,chain12.strut_length"


def evaluate(design_toml: str, dims: tuple[str, str], values: tuple[float, float], grid: str):
    """One grid point on a worker: (cost, feasible); cost NaN where the design is refused
    or no node is reachable."""
    import fullcircle as fc

    base = fc.Design.loads(design_toml)
    try:
        d = base.replace({dims[0]: values[0], dims[1]: values[1]})
    except fc.Error:
        return math.nan, False
    feasible = fc.check_design(d, grid=grid)["feasible"]
    try:
        cost = fc.allocate(d, method="optimum", grid=grid)["cost"]
    except fc.Error:
        cost = math.nan
    return cost, feasible


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scheduler", help="a Dask scheduler's address (default: a local cluster)")
    p.add_argument("--workers", type=int, default=2, help="workers of the local cluster [2]")
    p.add_argument("--design", help="a design file (default: the embedded default design)")
    p.add_argument("--dims", default=DEFAULT_DIMS, help=f"the two dimensions [{DEFAULT_DIMS}]")
    p.add_argument("--range", type=float, default=10.0, help="± percent around the design [10]")
    p.add_argument("--steps", type=int, default=11, help="grid points along each dimension [11]")
    p.add_argument("--grid", default="36x21", help="the task-section grid NRxNZ [36x21]")
    p.add_argument("--out", required=True, help="the folder of sweep.csv and sweep.png")
    a = p.parse_args(argv)

    import fullcircle as fc

    dims = tuple(x.strip() for x in a.dims.split(","))
    if len(dims) != 2:
        p.error(f"--dims '{a.dims}': expected two dimension names separated by a comma")
    if not (0.0 < a.range < 100.0):
        p.error(f"--range {a.range}: must be in (0, 100)")
    if a.steps < 2:
        p.error(f"--steps {a.steps}: must be at least 2")
    base = fc.Design.load(a.design) if a.design else fc.Design.default()
    for d in dims:
        if d not in base.keys():
            p.error(f"--dims: '{d}' is not a dimension ({', '.join(base.keys())})")
    centre = [base[d] for d in dims]
    axes = [
        [c * (1.0 - a.range / 100.0) + c * 2.0 * a.range / 100.0 * i / (a.steps - 1) for i in range(a.steps)]
        for c in centre
    ]
    points = [(x, y) for x in axes[0] for y in axes[1]]
    os.makedirs(a.out, exist_ok=True)

    from dask.distributed import Client, LocalCluster

    t0 = time.perf_counter()
    if a.scheduler:
        client = Client(a.scheduler)
        cluster = None
    else:
        cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        text = base.dumps()
        futures = client.map(evaluate, [text] * len(points), [dims] * len(points), points,
                             [a.grid] * len(points), pure=False)
        results = client.gather(futures)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    seconds = time.perf_counter() - t0

    csv_path = os.path.join(a.out, "sweep.csv")
    tmp = csv_path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([dims[0], dims[1], "cost", "feasible"])
        for (x, y), (cost, ok) in zip(points, results):
            w.writerow([repr(x), repr(y), repr(cost), "true" if ok else "false"])
    os.replace(tmp, csv_path)
    heat_map(os.path.join(a.out, "sweep.png"), dims, axes, results, a.steps)
    print(f"{len(points)} designs in {seconds:.1f} s; wrote {csv_path} and sweep.png", file=sys.stderr)
    return 0


def heat_map(path, dims, axes, results, steps):
    """The cost over the two dimensions (log colour scale); infeasible designs crossed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    cost = np.array([r[0] for r in results], dtype=float).reshape(steps, steps).T
    ok = np.array([r[1] for r in results], dtype=bool).reshape(steps, steps).T
    from matplotlib.colors import LogNorm

    fig, ax = plt.subplots(figsize=(7, 5.5), dpi=110)
    finite = cost[np.isfinite(cost)]
    norm = LogNorm(vmin=finite.min(), vmax=finite.max()) if finite.size and finite.min() > 0 else None
    mesh = ax.pcolormesh(axes[0], axes[1], cost, shading="nearest", cmap="viridis", norm=norm)
    fig.colorbar(mesh, ax=ax, label="certified optimal cost Σ s_k/σ_k (log)")
    xs, ys = np.meshgrid(axes[0], axes[1])
    ax.scatter(xs[~ok], ys[~ok], marker="x", c="white", s=30, label="infeasible")
    feasible_cost = np.where(ok, cost, np.nan)
    if np.isfinite(feasible_cost).any():
        i = np.nanargmin(feasible_cost)
        ax.plot(xs.flat[i], ys.flat[i], "r*", ms=14, label="cheapest feasible")
    ax.legend(loc="upper right")
    ax.set_xlabel(f"{dims[0]} (mm)")
    ax.set_ylabel(f"{dims[1]} (mm)")
    ax.set_title("Certified optimal tolerance cost over two dimensions")
    fig.tight_layout()
    tmp = path + ".tmp.png"
    fig.savefig(tmp)
    plt.close(fig)
    os.replace(tmp, path)


if __name__ == "__main__":
    sys.exit(main())
