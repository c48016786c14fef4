"""Benchmark of the vibration model on N structure modes beside the two-mass model.

    python tests/benchmarks/bench_nmode.py [--quick] [--range]

1. Cost per evaluation (one configuration × drive × listed t_B: the exact peak of x2 over
   a 60 s window) of the coast-time sweep of `loadcheck.dynamics.sweep` on the N + 1
   system of `loadcheck.dynamics.structure_modes`, for N = 1 (the two-mass model of eq. 3,
   the paper's method), 2, 4 and 8 structure modes, with random cranes whose modes
   spread from 0.3 to 6 Hz (the 8-mode cranes reach 60 rad/s: the grid of the peak search
   follows the fastest mode), and the ratio to the two-mass model.
2. The same through the plugin (`stoelzner2020-nmode`: two sweeps, x2 and the load's own
   peak, with the two-mass comparison) per case × 11 t_B.
3. ``--range``: a 10,000-case working range (configuration × drive) with 8 modes through
   the plugin over 11 values of t_B (target ≤ 30 s): wall and CPU time, peak RSS, the
   solver path of the evaluations (``LOADCHECK_SOLVER`` forces one), ``--range-profile
   FILE`` cProfile statistics; ``--range-configurations`` (× 5 drives) another size.
   ``--write-range FILE`` writes that crane as JSON for a whole ``loadcheck run``.
4. ``--truncate``: what entering the high modes quasi-statically could gain at most: the
   8-mode cases with only their lowest 6, 4, 3 modes kept dynamic (the others dropped, no
   static share added), time per case and the largest change of Φ5,s against all 8.

5. ``--before-after``: through the plugin per case for 2, 4, 8 modes with every coupled
   mode dynamic (before) and with the high coupled modes of the torque searches by their
   static response where the bound allows (after, the default), beside stoelzner2020, the
   coupled modes frozen, and the 10,000-case × 8-mode estimate.
6. ``--torque-evaluation``: cost per evaluation (case × listed t_B) of the ring torque's
   peak over time (`largest_combination`) on all coupled modes and on the kept ones.
7. ``--kernel-split``: per evaluation (case × t_B, x2, rows of the plugin's cases) through
   the compiled t_B loop's rows (`coast_time_compiled.compiled_rows`: the row built from
   the cycle tables in the workspace, the peak search, every coordinate's state at t_max)
   and through the peak search alone (`peaks.kernel.search_batch` on the same rows as
   `Coordinate`s), with the window ×1, ×2, ×4, and the grid points per evaluation
   (on the selected segments, and of those evaluated): what grows with the window.

``--profile rectangular|jerk_limited`` sets the drives' profile (jerk time t_a/4).
``--solver numpy|compiled`` forces the solver path (``LOADCHECK_SOLVER``; part 1's
100 × 11 evaluations would otherwise take numpy's, the choice for so few).
``--search discrete|continuous`` sets ``analysis.coast_time_search`` of the plugin cases
(default: the model's default, continuous: the listed t_B and the worst between them).

CPU time best-of-n of this process on one thread (BLAS threads pinned to 1 below).
"""

from __future__ import annotations

import os

for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

import argparse  # noqa: E402
import time  # noqa: E402
from types import SimpleNamespace  # noqa: E402

import numpy as np  # noqa: E402

from loadcheck.dynamics.structure_modes import STRUCTURE, NModeModel, StructureModes  # noqa: E402
from loadcheck.dynamics.sweep import coast_time_sweeps  # noqa: E402
from loadcheck.dynamics.vibration_model import rope_stiffness  # noqa: E402

COAST_TIMES_S = [float(t) for t in range(0, 21, 2)]


def random_modes(rng: np.random.Generator, n: int, count: int, radius: np.ndarray
                 ) -> StructureModes:
    """Random structure modes: the first near the jib's 0.3–0.8 Hz with p ≈ 0.9, the others
    up to 6 Hz with small participations (a complete-ish set)."""
    low = rng.uniform(2.0, 5.0, (n, 1))
    omega = np.sort(np.concatenate([low, low * rng.uniform(1.3, 12.0, (n, count - 1))],
                                   axis=1), axis=1)
    mass = rng.uniform(5e3, 3e4, (n, count)) * np.linspace(1.0, 4.0, count)
    phi = 1 / np.sqrt(mass) * rng.choice([-1.0, 1.0], (n, count))
    share = np.full((n, count), 0.1 / max(count - 1, 1))
    share[:, 0] = 0.9 if count > 1 else 1.0
    gamma = share * radius[:, None] / phi
    return StructureModes(omega, phi, gamma)


def sweep_time(count: int, n: int, repeat: int, seed: int = 1) -> float:
    rng = np.random.default_rng(seed)
    m1 = rng.uniform(1e3, 1.2e4, n)
    length = rng.uniform(0.7, 46.0, n)
    radius = rng.uniform(10.0, 75.0, n)
    model = NModeModel(m1, rope_stiffness(m1, length), radius, random_modes(rng, n, count,
                                                                             radius))
    mass, stiffness, load = model.matrices()
    drives = [SimpleNamespace(speed_rad_s=s, acceleration_rad_s2=a, jerk_time_s=None,
                              profile="rectangular")
              for s, a in zip(rng.uniform(0.01, 0.045, n), rng.uniform(0.0012, 0.004, n),
                              strict=True)]
    analysis = SimpleNamespace(coast_times_s=COAST_TIMES_S, duration_s=60.0,
                               damping_ratio=0.0, coast_time_search="discrete")
    slowest = np.full(n, 0.2)

    def run() -> None:
        coast_time_sweeps(drives, [analysis] * n, mass, stiffness, load, slowest, STRUCTURE)

    return best_time(run, repeat) / (n * len(COAST_TIMES_S))


SEARCH: str | None = None
"""``analysis.coast_time_search`` of the plugin cases (None: the model's default)."""


PROFILE = "rectangular"
"""The drives' motion profile (``--profile``); jerk-limited: jerk time a quarter of t_a."""


def plugin_cases(count: int, n_configurations: int, n_drives: int, seed: int = 2,
                 keep: int | None = None):
    """Cases of a crane whose configurations give `count` structure modes."""
    from loadcheck.configurations import configurations_of
    from loadcheck.descriptors import Case
    from loadcheck.validation import validate_crane

    data = crane_data(count, n_configurations, n_drives, seed, keep)
    crane = validate_crane(data, "bench.json")
    return [Case(crane, c, d) for c in configurations_of(crane) for d in crane.drives]


def crane_data(count: int, n_configurations: int, n_drives: int, seed: int = 2,
               keep: int | None = None) -> dict:
    """The JSON crane definition of `plugin_cases` (``--write-range`` writes it)."""
    rng = np.random.default_rng(seed)
    radius = rng.uniform(10.0, 75.0, n_configurations)
    modes = random_modes(rng, n_configurations, count, radius)
    data = {
        "schema_version": "1",
        "crane": {"manufacturer": "Bench", "model": "N modes", "type": "top_slewing"},
        "masses": {"items": [{"name": "jib", "mass_kg": 1e4, "radius_m": 35.0}]},
        "drives": [{"name": f"D{k}", "speed_rad_s": float(s), "acceleration_rad_s2": float(a),
                    **({"profile": "jerk_limited", "jerk_time_s": 0.25 * float(s / a)}
                       if PROFILE == "jerk_limited" else {})}
                   for k, (s, a) in enumerate(zip(rng.uniform(0.01, 0.045, n_drives),
                                                  rng.uniform(0.0012, 0.004, n_drives),
                                                  strict=True))],
        "configurations": [
            {"name": f"C{i}", "load_kg": float(rng.uniform(1e3, 1.2e4)),
             "radius_m": float(radius[i]), "rope_length_m": float(rng.uniform(0.7, 46.0)),
             "structure_modes": [{"omega_rad_s": float(w), "phi_s": float(p),
                                  "gamma": float(g)} for w, p, g in zip(
                 modes.omega_rad_s[i], modes.phi_s[i], modes.gamma[i], strict=True)][:keep]}
            for i in range(n_configurations)],
        "analysis": {"coast_times_s": COAST_TIMES_S,
                     **({"coast_time_search": SEARCH} if SEARCH else {})},
        "design": {"phi5_assumed": 1.5},
    }
    return data


def plugin_time(count: int, n_configurations: int, n_drives: int, repeat: int) -> float:
    from loadcheck.plugins import stoelzner2020_nmode as nm

    cases = plugin_cases(count, n_configurations, n_drives)
    return best_time(lambda: nm.evaluate_cases(cases), repeat) / len(cases)


def two_mass_plugin_time(n_configurations: int, n_drives: int, repeat: int) -> float:
    """stoelzner2020 on the same kind of cases given by k2, m2 (one mode, p = 1)."""
    from loadcheck.plugins import stoelzner2020 as vm

    cases = plugin_cases(1, n_configurations, n_drives)
    return best_time(lambda: vm.evaluate_cases(cases), repeat) / len(cases)


def best_time(fn, repeat: int) -> float:
    fn()
    times = []
    for _ in range(repeat):
        start = time.process_time()
        fn()
        times.append(time.process_time() - start)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer cases and repeats")
    parser.add_argument("--range", action="store_true", help="the 10,000-case range")
    parser.add_argument("--truncate", action="store_true",
                        help="the most entering high modes quasi-statically could gain")
    parser.add_argument("--search", choices=["discrete", "continuous"],
                        help="analysis.coast_time_search of the plugin cases")
    parser.add_argument("--only", choices=["sweep", "plugin", "none"],
                        help="run one of parts 1-2 only (none: neither)")
    parser.add_argument("--before-after", action="store_true",
                        help="per case with and without the quasi-static high modes")
    parser.add_argument("--screen-before-after", action="store_true",
                        help="per case with the continuous t_B searches over the whole "
                             "range (before) and behind the Lipschitz screen (after)")
    parser.add_argument("--torque-evaluation", action="store_true",
                        help="per evaluation of the torque peak, all modes and kept ones")
    parser.add_argument("--kernel-split", action="store_true",
                        help="rows through the t_B loop against the peak search alone")
    parser.add_argument("--profile", choices=["rectangular", "jerk_limited"],
                        default="rectangular")
    parser.add_argument("--solver", choices=["numpy", "compiled"],
                        help="force the solver path (LOADCHECK_SOLVER)")
    parser.add_argument("--range-configurations", type=int, default=2000,
                        help="configurations of --range (× 5 drives; 2000: 10,000 cases)")
    parser.add_argument("--range-profile", metavar="FILE",
                        help="with --range: write cProfile statistics of the run to FILE")
    parser.add_argument("--write-range", metavar="FILE",
                        help="write the --range crane (JSON) to FILE for a whole CLI run")
    args = parser.parse_args()
    if args.solver:
        from loadcheck.dynamics.solver import SOLVER_ENV

        os.environ[SOLVER_ENV] = args.solver
    if args.write_range:
        import json

        with open(args.write_range, "w", encoding="utf-8") as out:
            json.dump(crane_data(8, args.range_configurations, 5), out)
        return
    global SEARCH, PROFILE
    SEARCH = args.search
    PROFILE = args.profile
    n, repeat = (100, 1) if args.quick else (400, 3)
    configurations, drives = (12, 4) if args.quick else (60, 7)
    if args.only in (None, "sweep"):
        print("1. coast-time sweep of x2, cost per evaluation (case × t_B)")
        base = None
        for count in (1, 2, 4, 8):
            t = sweep_time(count, n, repeat)
            base = base or t
            label = "two-mass (N = 1)" if count == 1 else f"N = {count}"
            print(f"   {label:17s} {t * 1e6:8.1f} µs   {t / base:5.2f} × two-mass")
    if args.only in (None, "plugin"):
        print(f"2. through the plugins, per case (× 11 t_B, search {SEARCH or 'default'})")
        two = two_mass_plugin_time(configurations, drives, repeat)
        print(f"   stoelzner2020 (two-mass)        {two * 1e3:7.2f} ms")
        for count in (1, 2, 4, 8):
            t = plugin_time(count, configurations, drives, repeat)
            print(f"   stoelzner2020-nmode N = {count:<2d}      {t * 1e3:7.2f} ms   "
                  f"{t / two:5.2f} × stoelzner2020")
    if args.truncate:
        truncate(configurations, drives, repeat)
    if args.before_after:
        before_after(configurations, drives, repeat)
    if args.screen_before_after:
        screen_before_after(configurations, drives, repeat)
    if args.torque_evaluation:
        torque_evaluation(n, repeat)
    if args.kernel_split:
        kernel_split(8, 60, 5, repeat)
    if args.range:
        working_range(args.range_configurations, args.range_profile)


def kernel_split(count: int, n_configurations: int, n_drives: int, repeat: int) -> None:
    """Part 7: rows (case, t_B) of x2 through `compiled_rows` and through the peak search
    alone on the same rows (15 random t_B in 0…20 s per case), window ×1, ×2, ×4."""
    from loadcheck.plugins import stoelzner2020_nmode as nmode

    from loadcheck.dynamics import modal_system
    from loadcheck.dynamics.coast_time import _problem, compiled_constants
    from loadcheck.dynamics.coast_time_compiled import compiled_rows
    from loadcheck.dynamics.peaks import compiled
    from loadcheck.dynamics.peaks.coordinate import Coordinate

    cases = [c for c in plugin_cases(count, n_configurations, n_drives)
             if c.drive.profile == PROFILE]
    n = len(cases)
    conf = [c.configuration for c in cases]
    modes = [nmode.modes_of(c) for c in cases]
    m1 = np.array([c.load_kg for c in conf])
    model = NModeModel(m1, rope_stiffness(m1, np.array([c.rope_length_m for c in conf])),
                       np.array([c.radius_m for c in conf]),
                       StructureModes(*(np.array([m[k] for m in modes]) for k in range(3))))
    system = modal_system(*model.matrices()[:2], 0.0)
    load = model.matrices()[2]
    drive = [c.drive for c in cases]
    speed = np.array([d.speed_rad_s for d in drive])
    accel = np.array([d.acceleration_rad_s2 for d in drive])
    braking = np.array([d.braking_rad_s2 for d in drive])
    jerk = (np.array([d.jerk_time_s for d in drive]) if PROFILE == "jerk_limited"
            else None)
    window, _ = nmode._window(cases, system.natural_frequencies_rad_s[:, 0])
    rng = np.random.default_rng(0)
    case = np.repeat(np.arange(n), 15)
    coast = rng.uniform(0.0, 20.0, case.size)
    kernel = compiled._kernel()
    print(f"7. x2 per evaluation, {count} modes, {case.size} rows, profile {PROFILE}")
    for scale in (1.0, 2.0, 4.0):
        win = window * scale
        cycles = _problem(system, load, PROFILE, speed, accel, jerk, np.zeros(n),
                          np.full(n, 20.0), STRUCTURE, win, braking).cycles
        row = Coordinate.of(cycles.table(case, cycles.excitation(case, coast)), STRUCTURE,
                            win[case])
        arrays = compiled._arrays(row, win[case])
        segment = np.empty(case.size, dtype=np.int64)
        tau = np.empty(case.size)
        tally = np.zeros(3, dtype=np.int64)

        def rows(cycles=cycles, win=win) -> None:
            compiled_rows(cycles, STRUCTURE, win, case, coast, compiled_constants(0.0))

        def search(arrays=arrays, segment=segment, tau=tau, tally=tally) -> None:
            tally[:] = 0
            kernel.search_batch(*arrays, 0, case.size, segment, tau, tally)

        t_rows = best_time(rows, repeat) / case.size
        t_search = best_time(search, repeat) / case.size
        points, evaluated = tally[:2] / case.size
        print(f"   window ×{scale:.0f} (mean {np.mean(win):4.0f} s): rows {t_rows * 1e6:5.1f} µs,"
              f" peak search alone {t_search * 1e6:5.1f} µs; grid points {points:5.0f},"
              f" evaluated {evaluated:4.0f}")


def working_range(n_configurations: int, profile_to: str | None) -> None:
    """One run of `n_configurations` × 5 drives with 8 modes through the plugin: wall and
    CPU time, peak RSS of the process, and which solver path computed the evaluations
    (`loadcheck.dynamics.solver`; ``LOADCHECK_SOLVER`` forces one)."""
    import resource

    from loadcheck.plugins import stoelzner2020_nmode as nm

    from loadcheck.dynamics import solver

    cases = plugin_cases(8, n_configurations, 5)
    before = solver.evaluations_by_path()
    profiler = None
    if profile_to:
        import cProfile

        profiler = cProfile.Profile()
        profiler.enable()
    wall, cpu = time.perf_counter(), time.process_time()
    nm.evaluate_cases(cases)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    if profiler is not None:
        profiler.disable()
        profiler.dump_stats(profile_to)
    used = {k: v - before.get(k, 0) for k, v in solver.evaluations_by_path().items()}
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    load = os.getloadavg()[0]
    print(f"3. {len(cases)} cases with 8 modes through stoelzner2020-nmode (profile "
          f"{PROFILE}, search {SEARCH or 'default'}): wall {wall:.1f} s, CPU {cpu:.1f} s, "
          f"peak RSS {rss:.0f} MiB, evaluations by path {used}, load {load:.1f}")


def before_after(n_configurations: int, n_drives: int, repeat: int) -> None:
    """Per case through the plugin, every coupled mode dynamic against the default."""
    from loadcheck.plugins import stoelzner2020_nmode as nm

    print(f"5. per case, profile {PROFILE}, search {SEARCH or 'default'}, "
          f"{n_configurations * n_drives} cases, best of {repeat}")
    two = two_mass_plugin_time(n_configurations, n_drives, repeat)
    print(f"   stoelzner2020 (two-mass)   {two * 1e3:8.2f} ms")
    default = nm.QUASI_STATIC_TOLERANCE
    for count in (2, 4, 8):
        cases = plugin_cases(count, n_configurations, n_drives)
        nm.QUASI_STATIC_TOLERANCE = -1.0
        before = best_time(lambda cases=cases: nm.evaluate_cases(cases), repeat) / len(cases)
        nm.QUASI_STATIC_TOLERANCE = default
        after = best_time(lambda cases=cases: nm.evaluate_cases(cases), repeat) / len(cases)
        frozen = np.concatenate([np.asarray(b.quantities["quasi_static_modes_ring_torque"])
                                 for b in nm.evaluate_cases(cases)])
        print(f"   N = {count}: before {before * 1e3:8.2f} ms ({before / two:5.2f} × two-mass), "
              f"after {after * 1e3:8.2f} ms ({after / two:5.2f} ×), {before / after:4.2f} × "
              f"faster; torque search froze {np.mean(frozen):.2f} of {count + 1} coupled "
              f"modes on average ({np.mean(frozen > 0):.0%} of cases)")
        if count == 8:
            print(f"   10,000 cases × 8 modes: before {before * 1e4:7.0f} s, after "
                  f"{after * 1e4:7.0f} s (target 30 s)")


def screen_before_after(n_configurations: int, n_drives: int, repeat: int) -> None:
    """Per case through the plugin, the continuous t_B searches over the whole range
    (``SCREENED = False``) and behind the Lipschitz screen (the default), interleaved,
    beside stoelzner2020; the largest difference of Φ5,s and the ring torque."""
    from loadcheck.plugins import stoelzner2020_nmode as nm

    print(f"7. per case, profile {PROFILE}, search {SEARCH or 'default'}, "
          f"{n_configurations * n_drives} cases, best of {repeat}, load "
          f"{os.getloadavg()[0]:.1f}")
    two = two_mass_plugin_time(n_configurations, n_drives, repeat)
    print(f"   stoelzner2020 (two-mass)   {two * 1e3:8.2f} ms")
    for count in (2, 4, 8):
        cases = plugin_cases(count, n_configurations, n_drives)
        times = {False: [], True: []}
        answers = {}
        nm.evaluate_cases(cases)
        for _ in range(repeat):
            for screened in (False, True):
                nm.SCREENED = screened
                start = time.process_time()
                answers[screened] = nm.evaluate_cases(cases)
                times[screened].append(time.process_time() - start)
        nm.SCREENED = True
        before, after = (min(times[k]) / len(cases) for k in (False, True))
        worst = 0.0
        for a, b in zip(answers[False], answers[True], strict=True):
            for x, y in ((a.factors["phi5_structure"], b.factors["phi5_structure"]),
                         (a.quantities["slewing_ring_torque_nm"],
                          b.quantities["slewing_ring_torque_nm"])):
                worst = max(worst, float(np.max(np.abs(y / x - 1))))
        print(f"   N = {count}: whole range {before * 1e3:8.2f} ms ({before / two:5.2f} × "
              f"two-mass), screened {after * 1e3:8.2f} ms ({after / two:5.2f} ×), "
              f"{before / after:4.2f} × faster; largest |ΔΦ5,s|, |ΔT_ring| {worst:.1e}; "
              f"load {os.getloadavg()[0]:.1f}")


def torque_evaluation(n: int, repeat: int) -> None:
    """The ring torque's peak over one cycle per listed t_B on all coupled modes, and on
    the kept ones with the frozen ones' static share (the cases keeping the median count)."""
    from loadcheck.dynamics import modal_system
    from loadcheck.dynamics.combination import SlewingCycles, combination_sweep
    from loadcheck.dynamics.structure_modes import cycle_variation, quasi_static_split

    print(f"6. ring torque peak per evaluation (case × listed t_B), profile {PROFILE}")
    base = None
    for count in (1, 2, 4, 8):
        rng = np.random.default_rng(3)
        m1 = rng.uniform(1e3, 1.2e4, n)
        length = rng.uniform(0.7, 46.0, n)
        radius = rng.uniform(10.0, 75.0, n)
        modes = random_modes(rng, n, count, radius)
        model = NModeModel(m1, rope_stiffness(m1, length), radius, modes)
        mass, stiffness, load = model.matrices()
        j_s = 1.1 * modes.captured_inertia_kg_m2()
        on_state, direct = model.torque_coefficients(j_s)
        speed, accel = rng.uniform(0.01, 0.045, n), rng.uniform(0.0012, 0.004, n)
        jerk = 0.25 * speed / accel if PROFILE == "jerk_limited" else None
        rigid = ((j_s + m1 * radius**2) * accel)[:, None]
        split = quasi_static_split(mass, stiffness, load, on_state[:, None, :], rigid, 0.0,
                                   cycle_variation(PROFILE, speed, accel, jerk))
        runs = {"all modes": (np.arange(n), mass, stiffness, load, on_state, direct)}
        kept = int(np.median(split.kept))
        if kept < count + 1:
            rows = np.flatnonzero(split.kept == kept)
            m, k, b = split.reduced(rows)
            w, c = split.output(rows, on_state[rows], direct[rows])
            runs[f"kept {kept} of {count + 1} ({rows.size} cases)"] = (rows, m, k, b, w, c)
        line = []
        for label, (rows, m, k, b, w, c) in runs.items():
            system = modal_system(m, k)
            cycles = SlewingCycles(PROFILE, speed[rows], accel[rows],
                                   None if jerk is None else jerk[rows])
            listed = [COAST_TIMES_S] * rows.size

            def run(system=system, b=b, cycles=cycles, w=w, c=c, listed=listed) -> None:
                combination_sweep(system, b, cycles, w, c, 80.0, listed, False)

            t = best_time(run, repeat) / (rows.size * len(COAST_TIMES_S))
            base = base or t
            line.append(f"{label} {t * 1e6:7.1f} µs ({t / base:4.2f} × two-mass)")
        print(f"   N = {count}: " + "; ".join(line))


def truncate(n_configurations: int, n_drives: int, repeat: int) -> None:
    """What entering the modes above the lowest `keep` quasi-statically would give: the
    cases solved with the lowest modes only (time per case: the gain), and Φ5,s against
    all 8 modes, (a) truncated (the modes dropped, Φ5,s on the truncated statics) and
    (b) quasi-static entry: x2(t_max) of the low modes plus the dropped modes' static
    share there, x2,i = (φ_i(s)²·k1·x1 − φ_i(s)·Γ_i·φ̈)/ω_i², over x2,m of all modes."""
    from loadcheck.plugins import stoelzner2020_nmode as nm

    def run(keep: int | None) -> tuple[list, dict[str, np.ndarray], float]:
        cases = plugin_cases(8, n_configurations, n_drives, keep=keep)
        t = best_time(lambda: nm.evaluate_cases(cases), repeat) / len(cases)
        batches = nm.evaluate_cases(cases)
        order = {id(c): i for i, c in enumerate(cases)}
        out: dict[str, np.ndarray] = {}
        for name in ("x2_at_t_max_m", "x1_at_t_max_m", "t_max_s", "coast_time_s"):
            out[name] = np.empty(len(cases))
        out["phi5_structure"] = np.empty(len(cases))
        for batch in batches:
            rows = [order[id(c)] for c in batch.cases]
            out["phi5_structure"][rows] = batch.factors["phi5_structure"]
            for name in ("x2_at_t_max_m", "x1_at_t_max_m", "t_max_s", "coast_time_s"):
                out[name][rows] = batch.quantities[name]
        return cases, out, t

    full_cases, full, base = run(None)
    configurations = [c.configuration for c in full_cases]
    m1 = np.array([c.load_kg for c in configurations])
    k1 = rope_stiffness(m1, [c.rope_length_m for c in configurations])
    r = np.array([c.radius_m for c in configurations])
    omega = np.array([[m.omega_rad_s for m in c.structure_modes] for c in configurations])
    phi = np.array([[m.phi_s for m in c.structure_modes] for c in configurations])
    gamma = np.array([[m.gamma for m in c.structure_modes] for c in configurations])
    a_max = r * np.array([c.drive.largest_acceleration_rad_s2 for c in full_cases])
    _, x2_m, _ = NModeModel(m1, k1, r, StructureModes(omega, phi, gamma)).quasi_static(a_max)
    check = np.max(np.abs(np.abs(full["x2_at_t_max_m"] / x2_m) / full["phi5_structure"] - 1))
    print(f"4. 8-mode cases, modes above the lowest kept entered quasi-statically "
          f"(search {SEARCH or 'default'}; {len(full_cases)} cases; all 8 modes: "
          f"{base * 1e3:.2f} ms per case, |x2(t_max)/x2,m| = Φ5,s to {check:.1e})")
    for keep in (6, 4, 3, 2):
        cases, low, t = run(keep)
        accel = nm._angular_acceleration(cases, low["coast_time_s"], low["t_max_s"])
        drop = slice(keep, None)
        static = np.sum((phi[:, drop] ** 2 * (k1 * low["x1_at_t_max_m"])[:, None]
                         - phi[:, drop] * gamma[:, drop] * accel[:, None])
                        / omega[:, drop] ** 2, axis=1)
        quasi = np.abs((low["x2_at_t_max_m"] + static) / x2_m)
        truncated = np.max(np.abs(low["phi5_structure"] / full["phi5_structure"] - 1))
        entered = np.max(np.abs(quasi / full["phi5_structure"] - 1))
        top = np.median(omega[:, keep - 1])
        print(f"   lowest {keep} dynamic (median top ω {top:5.1f} rad/s): {t * 1e3:8.2f} ms, "
              f"{base / t:5.2f} × faster; max |ΔΦ5,s| truncated {truncated:.3%}, "
              f"quasi-static entry {entered:.3%}")


if __name__ == "__main__":
    main()
