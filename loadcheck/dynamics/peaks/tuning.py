"""Every tuning constant of the peak search, in one place.

None of them trades accuracy for speed unless its note says so: the search is exact to
rounding whatever the grid (the grid only brackets, every bound is rigorous). They set
how much work is done where, and the slack kept for rounding.
"""

from __future__ import annotations

# --- what counts as the maximum ------------------------------------------------------

TIE_TOLERANCE = 1e-9
"""Crests within this fraction of the global maximum count as equal: the earliest wins."""

ROUNDING = 1e-12
"""Slack, relative to a segment's bound on |q|, for the rounding of grid values."""

KEEP = 1.0 - TIE_TOLERANCE - ROUNDING
"""Fraction of the best value that a candidate must be able to reach to be kept."""

BOUND_SLACK = 1e-12
"""Relative margin added to the bounds on |q|, |q̈| and |q⃛| for the rounding of their sums."""

# --- the grid (step 1) ---------------------------------------------------------------

POINTS_PER_PERIOD = 8
"""Grid points per period of the fastest mode (only for bracketing, not for accuracy)."""

POINTS_PER_WINDOW = 16
"""Grid points at least over the window (the step is at most t_end / this)."""

BLOCK = 16
"""B: grid points per row of the matrix product (the length of the short table); a power
of 2 (the compiled path takes e^{λBh} as e^{λh} squared)."""

BOUND_BLOCK = 4
"""Grid intervals (a power of 2 dividing `BLOCK`) per block bound of the compiled path: a
rigorous bound on |q| over each run of this many intervals, from the phasors at its two
ends (`kernel`), and the points inside are evaluated only where that bound can reach the
best value."""

ARC_SLACK = 1e-6
"""Relative margin on the imaginary parts when a block bound asks whether a mode's phase
passes 0 or π inside the block: rounding of the phasors can only widen the bound."""

CHUNK_POINTS = 200_000
"""Grid points evaluated at once (cases × points), to bound memory."""

PADDING = 2.0
"""Cases of a chunk have at most this ratio of grid rows (each is padded to the longest)."""

GROUP_ROWS = 512
"""Rows per shared table, on average, from which one matrix product per table beats a
batched product (numpy's per-case overhead against a Python loop over the tables)."""

# --- single-mode segments (step 0) ---------------------------------------------------

PHASE_WRAP = 1e-13
"""A crest phase within this fraction of 2π below 2π is taken as 0 (the segment's start),
so that rounding does not push the first crest a whole period later."""

# --- screening and subdivision (steps 2–3) -------------------------------------------

SUBDIVISIONS = 8
"""Into how many parts an ambiguous interval is split per round."""

MAX_ROUNDS = 12
"""Subdivision rounds at most (each divides the width by `SUBDIVISIONS`)."""

FLAT_TOLERANCE = 1e-10
"""An ambiguous interval that cannot rise more than this fraction of the best value above
its ends is settled by its ends (far inside the 1e-9 accuracy of the maximum)."""

# --- root refinement (step 3) --------------------------------------------------------

HERMITE_STEPS = 3
"""Newton steps on the cubic Hermite interpolant of q̇ for the iteration's start."""

NEWTON_ITERATIONS = 60
"""Safeguarded Halley steps at most per bracket (converges in two or three)."""

NEWTON_STEP_TOLERANCE = 1e-4
"""The iteration stops after a step below this fraction of the bracket (cubic
convergence: the error left is of order (ωh)²·1e-12·h, in the value below 1e-20)."""

NEWTON_STEP_ULPS = 4
"""… or below this many units in the last place of t (the step cannot get smaller)."""
