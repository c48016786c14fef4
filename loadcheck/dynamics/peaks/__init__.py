"""Global maximum of |q_k(t)| over a window, exact to rounding, for a batch of cases.

Sampling alone would miss the top of a peak by up to ½·|q̈|·(h/2)²; here sampling only
brackets, and every bracket that could hold the maximum is refined with the analytic
derivatives. On a segment of the excitation q_k(τ) = P(τ) + Σ_i Re(G_i·e^{λ_i τ}) (P a
polynomial of degree ≤ 3, G_i the modal amplitudes seen by coordinate k, `closed_form`).

0. Free lower bounds (`bounds`): q at every knot (the start values of the segments need
   no trigonometry) and at the window's end. A segment whose bound on |q| (|P| plus
   Σ|G_i|, envelopes ≤ 1) cannot reach the best value found so far is skipped,
   rigorously. Undamped segments with one oscillating mode and a constant P are solved
   outright (`single_mode`): |q| = |c0 + a·cos(ωτ + φ)| peaks at |c0| + a where
   cos(ωτ + φ) = sign(c0), or at the opposite crest or an end (the FEM 1.001 rope force:
   no search at all). A coordinate that may jump at its knots (`Coordinate.jumps`: a
   combination with a rectangular profile's φ̈) closes each segment on its own form: its
   end value is its left limit there, and at every knot inside the window the larger of
   the two one-sided limits is a crest (both at the knot's time; the right limit on
   equality), so one search per case covers both sides of every jump.
1. Every other segment gets a grid (`grid`) τ_j = j·h (j·h < L) and its end τ = L, with
   a step h of 1/`POINTS_PER_PERIOD` of the fastest mode's period: first the segment
   with the largest bound of each case, refined to its crests (steps 2–3), then the
   others that can still matter. The grid values are one matrix product: writing
   j = a·B + b (B = `BLOCK`), q_j = Σ_k A[a, k]·S[k, b] with A the block coefficients
   (Re and Im of G_i·e^{λ_i a B h}, P Taylor-shifted to a·B·h) and S the short table (Re
   and −Im of e^{λ_i b h}, (b·h)^p), both built by repeated multiplication from one
   complex exponential per mode — no trigonometric function per point. Cases of one
   decomposed system (`ModalSystem.source`, a t_B sweep) share S and the block phasors;
   then one product per table serves all their rows.
2. With rigorous bounds M2 ≥ |q̈| and M3 ≥ |q⃛| on the segment (from the closed-form
   amplitudes), an interval of width w can hold a value above its endpoints by at most
   M2·w²/8, and none above the degree-2 Taylor polynomial from either end over its half
   plus M3·(w/2)³/6 (q̇, q̈ at the ends from the same tables); intervals that cannot
   reach the best value are dropped (`screen`).
3. A remaining interval holds at most one zero of q̇ if q̈ cannot vanish there (q̈ of
   one sign at both ends with |q̈(a)| + |q̈(b)| > M3·w), or if |q̇| at both ends exceeds
   M3·w²/2 (q̇ deviates from its chord by at most M3·w²/8, so its zero is simple). If
   q̇ changes sign, a safeguarded Halley iteration on q̇ = 0 (q̈, q⃛ as derivatives,
   bisection as the fallback) from the root of the cubic Hermite interpolant of q̇
   finds that zero to machine precision, in two evaluations as a rule (`refine`).
   Intervals that pass neither test are subdivided and tested again.

Ties: in undamped free vibration equal crests recur (exactly, for one mode), so the
crest reported is the EARLIEST whose |q| is within `TIE_TOLERANCE` (relative) of the
global maximum; every pruning test above keeps what could come within that tolerance.
t_max is then stable under rounding-level changes of the input, and the value reported is
the global maximum to `TIE_TOLERANCE` (exactly it unless two crests are that close).

Two paths compute these steps with the same constants and give the same answer (1e-12,
the same t_max; tests/loadcheck/dynamics/test_compiled.py): the numpy path over the whole
batch at once (the reference, and the fallback), and `kernel`, compiled with numba, case
by case (`compiled` loads it on first use, with its cache folder). The compiled path
evaluates a grid block by block (`BOUND_BLOCK` intervals): at the blocks' corners first,
with a rigorous bound on |q| over each block from the phasors there (per mode Re F lies
between its ends' values unless the phase passes 0 or π inside), and inside a block only
where that bound can reach the best value (about 33 of 85 grid points in random cases).
`loadcheck.dynamics.solver` chooses: ``LOADCHECK_SOLVER``, else the compiled one once a
process has asked for enough evaluations to pay for numba's start, and always for tuning.
Both work on a `Coordinate` (the searched quantity's coefficients per segment), so a
peak of another coordinate or of a combination of coordinates needs only its `Coordinate`.

Modules: `tuning` (every tuning constant, those named above among them, each with what
it sets), `coordinate` (the searched coordinate's coefficients per segment, evaluated
anywhere), `candidates` (the running best value and the crests), `bounds`, `single_mode`,
`grid`, `screen`, `refine` (the steps above), `search` (`peak_abs`: the steps in order, or
the compiled path), `compiled` and `kernel`.
"""

from __future__ import annotations

from loadcheck.dynamics.peaks.search import Peak, peak_abs

__all__ = ["Peak", "peak_abs"]
