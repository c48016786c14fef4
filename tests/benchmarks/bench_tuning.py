"""Benchmark of drive tuning (issue: the slewing ramp that keeps Φ5 within the design value).

    python tests/benchmarks/bench_tuning.py [--skip-cli] [--with-working-range]
                                            [--solvers numpy,compiled]

The bundled example crane (8 configurations × 7 drives), coast times searched
continuously between 0 and 20 s, every jerk time t_j on the 0.05 s grid up to t_a/2
(606 drive variants, 4,848 cases of the vibration model):

1. the jerk-time grid (what the issue's 20 s target is about): `tuning.tune` without
   the acceleration-time search and without the check, in this process;
2. the whole ``loadcheck tune`` command as a user runs it (a child process): the grid,
   the search for the acceleration time of every drive that has no feasible t_j (all
   seven at the example's Φ5 = 1.5), and the check through ``loadcheck run``.

With ``--search in-order|bisection|bisection-assumed|exhaustive`` only `tuning.tune` (grid and
acceleration-time search, no check) runs in this process with that acceleration-time
search (the bounded tuning curve; ``--exact-curve``: exact at every t_j), its CPU time
printed and (``--json PATH``) its answer written
('bisection-assumed': the skipped shorter t_a not checked, minimality on the monotonicity
assumption; ``--no-exits``: every case computed exactly, the reference);
``--pair`` runs the exhaustive search, the in-order one (the default) and the bisection on
the monotonicity assumption in this process and compares their answers;
``--breakdown SEARCH`` counts the time and evaluations by kind (curve, screens, full
judgements); ``--side-by-side`` runs the reference and the three
searches with decision exits in this process
and compares their answers; ``--compare A.json B.json`` says whether two such answers
decide and report the same (exactly: every factor to the bit). Before/after on one
commit: the same command with ``--search exhaustive --no-exits`` and ``--search bisection``.

With ``--solvers`` the whole command runs once per peak search (``LOADCHECK_SOLVER``; the
compiled one with the cache as it is: run it once before for a warm cache) and the
tunings must agree: same recommended t_j, feasible intervals and t_a needed per drive.

The machine may be shared: every figure is given as wall time and as CPU time
(`time.process_time` in this process, `resource.getrusage(RUSAGE_CHILDREN)` for the
child).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from loadcheck import tuning
from loadcheck.inputs import read_input
from loadcheck.plugin_manager import load_plugins

EXAMPLE = Path(__file__).parents[2] / "templates" / "example-crane.json"
TARGET_S = 20.0


def explicit_example(folder: Path) -> Path:
    """The example's 8 explicit configurations × 7 drives (issue 15's benchmark); the
    example's working range adds 180 configurations (`--with-working-range`)."""
    data = json.loads(EXAMPLE.read_text(encoding="utf-8"))
    data.pop("working_range", None)
    path = folder / "example-explicit.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


def grid_stage(source: Path) -> None:
    registry = load_plugins()
    loaded = read_input(source, registry, {})
    wall, cpu = time.perf_counter(), time.process_time()
    result = tuning.tune(loaded, registry, check=False, search_acceleration_time=False)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    variants = sum(len(d.curve) for d in result.drives)
    cases = variants * len(result.configuration_names)
    print(f"1. jerk-time grid: {len(result.configuration_names)} configurations × "
          f"{len(result.drives)} drives, {variants} (drive, t_j) variants, {cases} cases, "
          f"t_B continuous {result.coast_time_range_s[0]:g}…{result.coast_time_range_s[1]:g} s")
    print(f"   wall {wall:.1f} s, CPU {cpu:.1f} s (target {TARGET_S:g} s); "
          f"{cpu / cases * 1e3:.2f} ms CPU per case")


def whole_command(source: Path, solver: str | None = None) -> dict:
    env = {**os.environ}
    if solver is not None:
        env["LOADCHECK_SOLVER"] = solver
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "tuning.json"
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        wall = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "loadcheck.cli", "tune", str(source),
                               "--json", str(out), "--quiet"], capture_output=True, text=True,
                              env=env)
        wall = time.perf_counter() - wall
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        answer = json.loads(out.read_text()) if out.exists() else {}
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    print(f"2. loadcheck tune {source.name} (grid, acceleration-time search, check)"
          f"{'' if solver is None else ', ' + solver}: exit {done.returncode}, wall "
          f"{wall:.1f} s, CPU {cpu:.1f} s, peak memory {after.ru_maxrss / 1024:.0f} MB")
    for line in done.stdout.splitlines():
        if "would" in line or "check" in line:
            print("   " + line.strip())
    return answer


def decisions(answer: dict) -> list:
    """What a tuning decides per drive (not how long it took or when); factors to 1e-10."""
    out = []
    for d in answer.get("drives", []):
        needed = d.get("at_acceleration_time_needed") or {}
        curve = d["tuning_curve"]
        kinds = curve.get("governing_factor_is") or ["exact"] * len(curve["jerk_time_s"])
        out.append((d["jerk_time_s"], d["feasible_jerk_times_s"],
                    d["acceleration_time_s_needed"], needed.get("jerk_time_s"),
                    needed.get("feasible_jerk_times_s"), curve["feasible"],
                    [None if f is None or kind != "exact" else float(f"{f:.10e}")
                     for f, kind in zip(curve["governing_factor"], kinds, strict=True)]))
    return out


def search_stage(source: Path, search: str, json_path: str | None, exits: bool = True,
                 exact_curve: bool = False) -> dict:
    registry = load_plugins()
    loaded = read_input(source, registry, {})
    wall, cpu = time.perf_counter(), time.process_time()
    result = tuning.tune(loaded, registry, check=False,
                         acceleration_search=search.removesuffix("-assumed").replace(
                             "in-order", "in order"),
                         prove_minimality=not search.endswith("-assumed"),
                         decision_exits=exits, exact_curve=exact_curve)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    print(f"tune without the check, acceleration-time search {search}, decision exits "
          f"{'on' if exits else 'off'}, {'exact' if exact_curve else 'bounded'} curve: "
          f"wall {wall:.1f} s, CPU {cpu:.1f} s, peak memory "
          f"{resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB, load "
          f"{os.getloadavg()[0]:.1f}")
    for d in result.drives:
        if d.acceleration_search is not None:
            print(f"   {d.drive.name}: {d.acceleration_search.text()}")
    print("   " + next(n for n in result.notes if n.startswith("Peak search")))
    answer = json.loads(json.dumps(result.to_json(), default=str))
    if json_path:
        Path(json_path).write_text(json.dumps(answer), encoding="utf-8")
    return answer


def breakdown_stage(source: Path, search: str) -> None:
    """`tuning.tune` without the check, its evaluator calls counted by kind: the curve
    (exact, every t_j), the screens (at given coast times), the full judgements (decision
    exits) and the factors reported at the t_a needed; CPU and peak evaluations each."""
    from loadcheck.dynamics.solver import evaluations_by_path

    registry = load_plugins()
    loaded = read_input(source, registry, {})
    kinds: dict[str, list[float]] = {}
    original = tuning._Evaluator.__call__

    def counted(self, pairs, progress=None, decide_above=None, coast_times_s=None):
        exact = decide_above is not None and decide_above == float("inf")
        kind = ("curve" if exact and progress else "reported" if exact
                else "screen" if coast_times_s is not None else "judged in full")
        cpu, before = time.process_time(), sum(evaluations_by_path().values())
        got = original(self, pairs, progress, decide_above, coast_times_s)
        row = kinds.setdefault(kind, [0, 0, 0.0, 0])
        row[0] += 1
        row[1] += len(pairs)
        row[2] += time.process_time() - cpu
        row[3] += sum(evaluations_by_path().values()) - before
        return got

    tuning._Evaluator.__call__ = counted
    try:
        cpu = time.process_time()
        tuning.tune(loaded, registry, check=False, acceleration_search=search.removesuffix(
            "-assumed").replace("in-order", "in order"),
            prove_minimality=not search.endswith("-assumed"))
        cpu = time.process_time() - cpu
    finally:
        tuning._Evaluator.__call__ = original
    print(f"tune without the check, {search}: CPU {cpu:.1f} s, load "
          f"{os.getloadavg()[0]:.1f}")
    for kind, (calls, cases, seconds, evaluations) in kinds.items():
        print(f"   {kind}: {calls} calls, {cases:,} cases, CPU {seconds:.1f} s, "
              f"{evaluations:,.0f} peak evaluations")


def reported(answer: dict) -> list:
    """Everything a tuning decides and reports per drive, factors to the bit; of the
    tuning curve the feasibility of every point and the exact points (see `bounds_hold`
    for the lower bounds of a bounded curve)."""
    out = []
    for d in answer.get("drives", []):
        row = {k: v for k, v in d.items() if k not in ("acceleration_time_search",
                                                        "tuning_curve")}
        curve = d["tuning_curve"]
        kinds = curve.get("governing_factor_is") or ["exact"] * len(curve["jerk_time_s"])
        row["curve_feasible"] = list(zip(curve["jerk_time_s"], curve["feasible"],
                                         strict=True))
        row["curve_exact_points"] = [
            (curve["jerk_time_s"][i], curve["governing_factor"][i],
             curve["governing_factor_name"][i], curve["governing_configuration"][i])
            for i, kind in enumerate(kinds) if kind == "exact"]
        out.append(row)
    return out


def bounds_hold(bounded: dict, exact: dict) -> bool:
    """Every point of `bounded`'s curves is `exact`'s (all exact points) or at most it."""
    for b, e in zip(bounded.get("drives", []), exact.get("drives", []), strict=True):
        cb, ce = b["tuning_curve"], e["tuning_curve"]
        kinds = cb.get("governing_factor_is") or ["exact"] * len(cb["jerk_time_s"])
        for i, kind in enumerate(kinds):
            low, value = cb["governing_factor"][i], ce["governing_factor"][i]
            if not (low == value if kind == "exact" else low <= value):
                return False
    return True


def same_answers(a: dict, b: dict) -> bool:
    """The same decisions and reported values; where one curve is exact and the other
    bounded, the bounded one's exact points are the exact ones and its bounds below."""
    exact_a = a.get("tuning_curves", "exact") == "exact"
    exact_b = b.get("tuning_curves", "exact") == "exact"
    if exact_a == exact_b:
        return reported(a) == reported(b)
    bounded, exact = (b, a) if exact_a else (a, b)
    ours = reported(bounded)
    theirs = reported(exact)
    for o, t in zip(ours, theirs, strict=True):
        points = set(o.pop("curve_exact_points"))
        if not points <= set(t.pop("curve_exact_points")):
            return False
    return ours == theirs and bounds_hold(bounded, exact)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-cli", action="store_true", help="only the jerk-time grid")
    parser.add_argument("--with-working-range", action="store_true",
                        help="the example as shipped, its working range included")
    parser.add_argument("--solvers", help="e.g. numpy,compiled: the command with each")
    parser.add_argument("--search", choices=["in-order", "bisection", "bisection-assumed",
                                             "exhaustive"],
                        help="only tune (no check) with this acceleration-time search")
    parser.add_argument("--json", help="with --search: write the answer here")
    parser.add_argument("--breakdown", choices=["in-order", "bisection", "bisection-assumed",
                                                "exhaustive"],
                        help="tune (no check) with this search, the time and evaluations "
                             "by kind (curve, screens, full judgements)")
    parser.add_argument("--no-exits", action="store_true",
                        help="with --search: every case computed exactly (no decision "
                             "exits: the reference)")
    parser.add_argument("--exact-curve", action="store_true",
                        help="with --search: the tuning curve exact at every t_j (the "
                             "reference; default: the bounded curve)")
    parser.add_argument("--side-by-side", action="store_true",
                        help="in this process: the reference (exhaustive, every case exact), "
                             "then exhaustive and bisection with decision exits; same answers?")
    parser.add_argument("--pair", action="store_true",
                        help="in this process: the exhaustive search (decision exits), then "
                             "the in-order one (the default) and the bisection on the "
                             "monotonicity assumption; same answers? CPU ratios")
    parser.add_argument("--compare", nargs=2, metavar="JSON",
                        help="two answers of --search: the same?")
    args = parser.parse_args()
    if args.compare:
        a, b = (json.loads(Path(p).read_text(encoding="utf-8")) for p in args.compare)
        same = same_answers(a, b)
        print(f"the answers are {'identical' if same else 'DIFFERENT'} ({len(reported(a))} "
              "drives: intervals, recommendations, t_a needed, factors; the curves' exact "
              "points to the bit, their lower bounds at most the exact values) "
              f"[curves: {a.get('tuning_curves', 'exact')}, {b.get('tuning_curves', 'exact')}]")
        sys.exit(0 if same else 1)
    with tempfile.TemporaryDirectory() as folder:
        source = EXAMPLE if args.with_working_range else explicit_example(Path(folder))
        if args.breakdown:
            breakdown_stage(source, args.breakdown)
            return
        if args.search:
            search_stage(source, args.search, args.json, exits=not args.no_exits,
                         exact_curve=args.exact_curve)
            return
        if args.pair:
            times = []
            answers = []
            for search in ("exhaustive", "in-order", "bisection-assumed"):
                cpu = time.process_time()  # the exhaustive search with the exact curve
                answers.append(search_stage(source, search, None,
                                            exact_curve=search == "exhaustive"))
                times.append(time.process_time() - cpu)
            for name, answer, took in zip(("in order", "bisection (monotone)"),
                                          answers[1:], times[1:], strict=True):
                same = same_answers(answer, answers[0])
                print(f"   {name}: answers {'identical' if same else 'DIFFERENT'}; CPU / "
                      f"exhaustive = {took / times[0]:.3f} ({took:.1f} s / "
                      f"{times[0]:.1f} s); load {os.getloadavg()[0]:.1f}")
            return
        if args.side_by_side:
            reference = search_stage(source, "exhaustive", None, exits=False,
                                     exact_curve=True)
            for search in ("in-order", "exhaustive", "bisection"):
                same = same_answers(search_stage(source, search, None), reference)
                print(f"   answers {'identical to' if same else 'DIFFERENT from'} the "
                      "reference's")
            return
        if args.solvers:
            answers = [decisions(whole_command(source, s)) for s in args.solvers.split(",")]
            same = all(a == answers[0] for a in answers[1:])
            print(f"   the tunings {'agree' if same else 'DIFFER'} ({args.solvers})")
            return
        grid_stage(source)
        if not args.skip_cli:
            whole_command(source)


if __name__ == "__main__":
    main()
