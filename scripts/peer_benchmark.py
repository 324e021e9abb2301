#!/usr/bin/env python3
"""hexopt's optimizers against peers, through `hexopt eval`.

Drives `hexopt eval SCENARIO` (one search vector in, one cost out, per line) with pycma (CMA-ES,
sigma0 0.3 from the box centre, IPOP restarts), SciPy's dual_annealing and restarted Nelder-Mead,
all at the scenario's own evaluation budget, and runs hexopt's optimizers (`hexopt run`) on the same
scenario; prints, per scenario, each optimizer's median and worst best cost over the seeds and the
median number of evaluations it needed to come within 1 % of the best cost any run found (over all
runs: a run that never got there counts as slower than any that did).

    python3 scripts/peer_benchmark.py                      # every scenario below, 5 seeds
    python3 scripts/peer_benchmark.py --seeds 3 --only two_joint_swing_temporal
    python3 scripts/peer_benchmark.py --seeds 10 --jobs 2  # two seeds at a time (same figures)

The peers are installed from PyPI into their own environment (target/peer-venv) on first use.
Run from the repository root after `cargo build --release`.
"""

import argparse
from concurrent.futures import ProcessPoolExecutor
from functools import partial
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import warnings

# The peers' own warnings (pycma without matplotlib, SciPy's finite differences at a bound) would
# land in the tables this script prints.
warnings.simplefilter("ignore")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HEXOPT = os.path.join(ROOT, "target", "release", "hexopt")
VENV = os.environ.get("HEXOPT_PEER_VENV", os.path.join(ROOT, "target", "peer-venv"))

# The restarted annealing each scenario whose default is CMA-ES had as its default before.
ANNEALING_4 = 'optimizer={ type = "restarts", runs = 4, inner = { type = "annealing", polish = true } }'
ANNEALING_4_LOCAL = ('optimizer={ type = "restarts", runs = 4, inner = { type = "annealing", moves = "local",'
                     ' polish = true } }')
ANNEALING_2_LOCAL = ('optimizer={ type = "restarts", runs = 2, inner = { type = "annealing", moves = "local",'
                     ' polish = true, polish_budget = 200 } }')

# (label, scenario file, --set overrides, the restarted annealing where the default is another)
SCENARIOS = [
    ("two_joint_swing_temporal", "two_joint_swing_temporal.toml", [], ANNEALING_4_LOCAL),
    ("two_joint_swing, 3 knots", "two_joint_swing.toml", ["search.knots=3"], ANNEALING_4),
    ("two_joint_swing, 6 knots", "two_joint_swing.toml", ["search.knots=6"], ANNEALING_4),
    ("two_joint_swing_spatial", "two_joint_swing_spatial.toml", [], None),
    ("two_joint_obstacle", "two_joint_obstacle.toml", [], ANNEALING_4),
    ("excavator_swing_dump", "excavator_swing_dump.toml", [], ANNEALING_2_LOCAL),
    ("excavator_truck_loading", "excavator_truck_loading.toml", [], None),
]


def ensure_peers():
    """Re-runs this script inside the peers' environment, creating it first if needed."""
    python = os.path.join(VENV, "bin", "python")
    if sys.prefix == VENV:
        return
    if not os.path.exists(python):
        subprocess.run([sys.executable, "-m", "venv", VENV], check=True)
        subprocess.run([python, "-m", "pip", "install", "-q", "cma", "scipy", "numpy"], check=True)
    os.execv(python, [python, *sys.argv])


def sets(overrides):
    out = []
    for o in overrides:
        out += ["--set", o]
    return out


class Objective:
    """One `hexopt eval` process; counts evaluations and keeps the best-so-far trace."""

    def __init__(self, scenario, overrides, budget):
        self.proc = subprocess.Popen(
            [HEXOPT, "eval", os.path.join(ROOT, "scenarios", scenario), *sets(overrides)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            bufsize=1,
        )
        self.budget = budget
        self.evaluations = 0
        self.best = math.inf
        self.trace = []  # (evaluations, best) at each improvement

    def __call__(self, x):
        if self.evaluations >= self.budget:
            return math.inf
        clipped = [min(1.0, max(0.0, float(v))) for v in x]
        self.proc.stdin.write(",".join(repr(v) for v in clipped) + "\n")
        cost = float(self.proc.stdout.readline())
        self.evaluations += 1
        if cost < self.best:
            self.best = cost
            self.trace.append((self.evaluations, cost))
        return cost

    def close(self):
        self.proc.stdin.close()
        self.proc.wait()


def dimension_and_budget(scenario, overrides):
    """The search space's dimension (from `hexopt validate`) and the scenario's budget."""
    text = subprocess.run(
        [HEXOPT, "validate", os.path.join(ROOT, "scenarios", scenario), *sets(overrides)],
        check=True, capture_output=True, text=True,
    ).stdout
    dimension = int(text.split(" search coordinates")[0].split()[-1])
    return dimension, budget_of(scenario, overrides)


def budget_of(scenario, overrides):
    """The scenario's evaluation budget (its `budget`, hexopt's default 10,000 without one)."""
    import tomllib
    with open(os.path.join(ROOT, "scenarios", scenario), "rb") as f:
        return int(tomllib.load(f).get("budget", 10_000))


def run_cma(f, d, budget, seed):
    import cma
    options = {"bounds": [0.0, 1.0], "seed": seed + 1, "maxfevals": budget, "verbose": -9}
    cma.fmin(f, [0.5] * d, 0.3, options, restarts=9, incpopsize=2, bipop=False)


def run_dual_annealing(f, d, budget, seed):
    from scipy.optimize import dual_annealing
    dual_annealing(f, [(0.0, 1.0)] * d, maxfun=budget, seed=seed)


def run_nelder_mead(f, d, budget, seed):
    import numpy as np
    from scipy.optimize import minimize
    rng = np.random.default_rng(seed)
    x0 = np.full(d, 0.5)
    while f.evaluations < budget:
        left = budget - f.evaluations
        minimize(f, x0, method="Nelder-Mead", bounds=[(0.0, 1.0)] * d,
                 options={"maxfev": left, "xatol": 1e-6, "fatol": 1e-6})
        x0 = rng.random(d)


PEERS = [("pycma (IPOP)", run_cma), ("scipy dual_annealing", run_dual_annealing),
         ("scipy Nelder-Mead, restarted", run_nelder_mead)]


def peer_run(scenario, overrides, run, d, budget, seed):
    f = Objective(scenario, overrides, budget)
    try:
        run(f, d, budget, seed)
    finally:
        f.close()
    return f.best, f.trace


def hexopt_run(scenario, overrides, extra, seed):
    with tempfile.TemporaryDirectory() as out:
        subprocess.run(
            [HEXOPT, "run", os.path.join(ROOT, "scenarios", scenario), *sets(overrides), *sets(extra),
             "--seed", str(seed), "--quiet", "--out", out],
            check=True, capture_output=True,
        )
        with open(os.path.join(out, "result.json")) as f:
            r = json.load(f)
    trace, best = [], math.inf
    for step in r["history"]:
        if step["best"] < best:
            best = step["best"]
            trace.append((step["total_evaluations"], best))
    return r["best"]["cost"], trace


def to_within(trace, target):
    for evaluations, best in trace:
        if best <= target:
            return evaluations
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--only", help="run only the scenario with this label")
    parser.add_argument("--jobs", type=int, default=1,
                        help="seeds run at once (each run is one process; its figures do not depend on this)")
    args = parser.parse_args()
    ensure_peers()
    for label, scenario, overrides, annealing in SCENARIOS:
        if args.only and args.only != label:
            continue
        d, budget = dimension_and_budget(scenario, overrides)
        results = {}
        seeds = range(1, args.seeds + 1)
        # Processes, not threads: pycma draws from numpy's global generator, which threads would share.
        with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
            hexopt = [("hexopt default", []), ("hexopt cmaes (plain)", ['optimizer={ type = "cmaes" }'])]
            if annealing:
                hexopt.append(("hexopt restarted annealing (the default before)", [annealing]))
            for name, extra in hexopt:
                results[name] = list(pool.map(partial(hexopt_run, scenario, overrides, extra), seeds))
            for name, run in PEERS:
                results[name] = list(pool.map(partial(peer_run, scenario, overrides, run, d, budget), seeds))
        best_known = min(best for runs in results.values() for best, _ in runs)
        print(f"\n### {label} ({d} coordinates, budget {budget}; best known {best_known:.4f})\n")
        print("| optimizer | median best | worst best | median evaluations to within 1 % (of all runs) |")
        print("| --- | --- | --- | --- |")
        for name, runs in results.items():
            bests = [b for b, _ in runs]
            reach = [to_within(t, best_known * 1.01 if best_known > 0 else best_known + 0.01) for _, t in runs]
            # Over all runs, a run that never got there counting as slower than any that did.
            median = statistics.median([math.inf if r is None else r for r in reach])
            got_there = sum(r is not None for r in reach)
            median_reach = "never" if math.isinf(median) else f"{median:.0f}"
            median_reach += f" ({got_there}/{len(runs)} runs got there)"
            print(f"| {name} | {statistics.median(bests):.4f} | {max(bests):.4f} | {median_reach} |")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
