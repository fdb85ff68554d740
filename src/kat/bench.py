"""Benchmarks: ``python -m kat.bench sim|controllers|td|learning`` (learning: docs/learning.md).

Speeds are measured in this process and printed next to a reference run (the plain-Python simulator
on the same episodes), so the ratio, not the absolute figure, is what carries across machines.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np

from kat.sim import SimParams, Task, evaluate
from kat.sim.batch import default_workers
from kat.sim.reference import run_episode
from kat.sim.task import THESIS_TASKS

BASELINE_NAMES = ("hold", "random", "handcoded")


def bench_sim(tasks: list[str], policies: list[str], episodes: int, reference_episodes: int, repeats: int,
              seed: int, out=sys.stdout, regimes: tuple[str, ...] = ("text",)) -> list[dict]:
    """Compiled kernel versus reference, per regime, task and policy, on one core. Returns the rows
    printed; with several regimes, each regime's kernel speed is also given relative to the first's."""
    rows = []
    header = (f"{'task':<5} {'policy':<10} {'kernel cyc/s':>13} {'kernel ep/s':>12} "
              f"{'ref cyc/s':>10} {'ratio':>7} {'hold s':>7} {'passes':>7} {'episodes':>9} {'regime':>9} "
              f"{'vs ' + regimes[0]:>9}")
    print(header, file=out)
    first: dict[tuple[str, str], float] = {}
    for name, policy, regime in [(t, p, r) for t in tasks for p in policies for r in regimes]:
        task = Task.parse(name)
        params = SimParams.of_regime(regime)
        evaluate(task, policy, 4, seed, params)  # compile / load outside the timing
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            result = evaluate(task, policy, episodes, seed, params)
            times.append(time.perf_counter() - start)
        best = min(times)
        cycles = int(result.hold_cycles.sum())
        start = time.perf_counter()
        ref_cycles = sum(run_episode(task, params, seed, e, policy)["hold_cycles"]
                         for e in range(reference_episodes))
        ref_time = time.perf_counter() - start
        row = {
            "regime": regime, "task": task.name, "policy": policy,
            "kernel_cycles_per_s": cycles / best, "kernel_episodes_per_s": episodes / best,
            "reference_cycles_per_s": ref_cycles / ref_time,
            "mean_hold_s": float(result.hold_seconds.mean()), "mean_passes": float(result.passes.mean()),
            "episodes": episodes, "median_s": statistics.median(times),
        }
        row["ratio"] = row["kernel_cycles_per_s"] / row["reference_cycles_per_s"]
        first.setdefault((task.name, policy), row["kernel_cycles_per_s"])
        row["vs_first_regime"] = row["kernel_cycles_per_s"] / first[(task.name, policy)]
        rows.append(row)
        print(f"{task.name:<5} {policy:<10} {row['kernel_cycles_per_s']:>13,.0f} "
              f"{row['kernel_episodes_per_s']:>12,.0f} {row['reference_cycles_per_s']:>10,.0f} "
              f"{row['ratio']:>6.0f}x {row['mean_hold_s']:>7.2f} {row['mean_passes']:>7.2f} "
              f"{episodes:>9} {regime:>9} {row['vs_first_regime']:>8.1%}", file=out, flush=True)
    return rows


def bench_fidelity(episodes: int, seed: int, turnover: int | None, tasks: list[str] | None,
                   workers: int = 1, out=sys.stdout) -> list[dict]:
    """kat's released regime beside the reference table of RoboCup# (ratio per cell)."""
    from kat.sim.fidelity import compare, fidelity_params, format_rows, reference_table

    params = fidelity_params(turnover)
    meta = reference_table()
    print(f"released regime, turnover {params.turnover_cycles}, {episodes} episodes, seed {seed}; reference: "
          f"RoboCup# turnover {meta['turnover_cycles']}, {meta['episodes']} episodes per cell", file=out)
    rows = compare(episodes, seed, tasks=tasks, params=params, workers=workers)
    print(format_rows(rows), file=out)
    worst = max(abs(r["ratio"] - 1.0) for r in rows)
    print(f"largest deviation of a mean: {worst:.1%}", file=out)
    return rows


def bench_threads(task: str, episodes: int, seed: int, out=sys.stdout) -> None:
    """Throughput of the hand-coded policy with 1 thread versus every available core."""
    workers = default_workers()
    evaluate(task, "handcoded", 4, seed)
    rates = {}
    for w in sorted({1, workers}):
        start = time.perf_counter()
        result = evaluate(task, "handcoded", episodes, seed, workers=w)
        rates[w] = result.hold_cycles.sum() / (time.perf_counter() - start)
    for w, rate in rates.items():
        print(f"{task} handcoded, {w} thread(s): {rate:,.0f} cycles/s ({rate / rates[1]:.2f}x one thread)",
              file=out)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m kat.bench", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="what", required=True)
    sim = sub.add_parser("sim", help="simulator speed: compiled kernel versus the reference")
    sim.add_argument("--tasks", nargs="+", default=list(THESIS_TASKS), type=lambda s: Task.parse(s).name)
    sim.add_argument("--policies", nargs="+", default=list(BASELINE_NAMES), choices=BASELINE_NAMES)
    sim.add_argument("--episodes", type=int, default=2000, help="kernel episodes per measurement (>= 1000)")
    sim.add_argument("--reference-episodes", type=int, default=20)
    sim.add_argument("--repeats", type=int, default=3, help="kernel timings per cell; the best is shown")
    sim.add_argument("--seed", type=int, default=0)
    sim.add_argument("--threads", action="store_true", help="also measure multi-threaded throughput")
    sim.add_argument("--regimes", nargs="+", default=["text", "released"], choices=("text", "released"),
                     help="simulator regimes to time; speeds are also given relative to the first")
    fid = sub.add_parser("fidelity", help="the released regime beside RoboCup#'s reference hold times")
    fid.add_argument("--episodes", type=int, default=1000)
    fid.add_argument("--seed", type=int, default=1)
    fid.add_argument("--turnover", type=int, default=None, help="default: the reference table's (5)")
    fid.add_argument("--tasks", nargs="+", default=None, type=lambda s: Task.parse(s).name)
    fid.add_argument("--workers", type=int, default=1, help="threads (results do not depend on it)")
    ctl = sub.add_parser("controllers", help="compiled NEAT/HyperNEAT controllers and whole generations")
    ctl.add_argument("--tasks", nargs="+", default=["3v2", "6v5"], type=lambda s: Task.parse(s).name)
    ctl.add_argument("--pop-size", type=int, default=150)
    ctl.add_argument("--trials", type=int, default=30)
    ctl.add_argument("--seed", type=int, default=0)
    td = sub.add_parser("td", help="TD learning speed: learning episodes per second per task")
    td.add_argument("--tasks", nargs="+", default=list(THESIS_TASKS), type=lambda s: Task.parse(s).name)
    td.add_argument("--algorithm", default="sarsa", choices=("sarsa", "q"))
    td.add_argument("--episodes", type=int, default=3000, help="learning episodes per measurement")
    td.add_argument("--repeats", type=int, default=3, help="timings per task; the best is shown")
    td.add_argument("--seed", type=int, default=0)
    from kat.ne.learning_bench import add_parser as add_learning_parser

    add_learning_parser(sub)
    ovh = sub.add_parser("overhead", help="fixed cost of one workflow job versus a bare interpreter")
    ovh.add_argument("--repeats", type=int, default=5, help="fresh processes per measurement (median)")
    args = parser.parse_args(argv)
    if args.what == "learning":
        from kat.ne.learning_bench import main_learning

        return main_learning(args)
    if args.what == "sim":
        if args.episodes < 1 or args.reference_episodes < 1 or args.repeats < 1:
            parser.error("--episodes, --reference-episodes and --repeats must be positive")
        bench_sim(args.tasks, args.policies, args.episodes, args.reference_episodes, args.repeats, args.seed,
                  regimes=tuple(args.regimes))
        if args.threads:
            bench_threads("3v2", args.episodes, args.seed)
    elif args.what == "fidelity":
        if args.episodes < 1:
            parser.error("--episodes must be positive")
        bench_fidelity(args.episodes, args.seed, args.turnover, args.tasks, max(1, args.workers))
    elif args.what == "controllers":
        from kat.ne.bench import bench_controllers

        bench_controllers(args.tasks, args.pop_size, args.trials, args.seed)
    elif args.what == "td":
        from kat.td.bench import bench_td

        if args.episodes < 1 or args.repeats < 1:
            parser.error("--episodes and --repeats must be positive")
        bench_td(args.tasks, args.episodes, args.repeats, args.seed, args.algorithm)
    elif args.what == "overhead":
        from kat.overhead import bench_overhead

        bench_overhead(max(1, args.repeats))
    return 0


if __name__ == "__main__":
    np.seterr(all="raise")
    raise SystemExit(main())
