"""Step 1 of the search: |q| on a grid per segment, one matrix product of phasor tables,
and the screening of its intervals."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcheck.dynamics.excitation import FloatArray
from loadcheck.dynamics.peaks.candidates import Candidates
from loadcheck.dynamics.peaks.coordinate import (
    ComplexArray,
    Coordinate,
    IndexArray,
    mode_sum,
    undamped_orders,
)
from loadcheck.dynamics.peaks.screen import screen
from loadcheck.dynamics.peaks.tuning import (
    BLOCK,
    CHUNK_POINTS,
    GROUP_ROWS,
    PADDING,
    POINTS_PER_PERIOD,
    POINTS_PER_WINDOW,
    ROUNDING,
)


def target_step(row: Coordinate, window: FloatArray) -> FloatArray:
    """Grid step per case: `POINTS_PER_PERIOD` per period of the fastest mode."""
    omega = np.max(np.abs(row.lam), axis=0)
    by_period = np.where(omega > 0, 2 * np.pi / np.where(omega > 0, omega, 1.0), np.inf)
    return np.minimum(by_period / POINTS_PER_PERIOD, window / POINTS_PER_WINDOW)


def powers(base: ComplexArray, count: int) -> ComplexArray:
    """base^j for j < count: (M, count, G) from base (M, G), by repeated doubling.

    e^{λ(j+k)s} = e^{λjs}·e^{λks}: rounding grows with log2(count) only. The grid values
    serve the bracketing (with `ROUNDING` slack); every value reported is evaluated afresh.
    """
    out = np.empty((base.shape[0], count, base.shape[1]), dtype=complex)
    out[:, 0] = 1.0
    filled = 1
    power = base
    while filled < count:
        n = min(filled, count - filled)
        np.multiply(out[:, :n], power[:, None, :], out=out[:, filled:filled + n])
        filled += n
        power = power * power
    return out


@dataclass(frozen=True)
class Tables:
    """Phasor tables of the grid, shared by the cases of one system and step.

    ``group`` (n_cases,) the table of each case; ``short`` (M, B, G) e^{λ b h};
    ``long`` (M, A, G) e^{λ a B h}; ``right`` (G, K, B) the right factor of the grid's
    matrix product: Re e^{λ_i b h}, −Im e^{λ_i b h} and (b·h)^p.
    """

    group: IndexArray
    short: ComplexArray
    long: ComplexArray
    right: FloatArray

    @classmethod
    def of(
        cls, row: Coordinate, step: FloatArray, source: IndexArray | None, n_blocks: int
    ) -> Tables:
        n = row.n_cases
        if source is None:
            group, first = np.arange(n), np.arange(n)
        else:  # cases of one decomposed system and one step share their tables
            order = np.lexsort((step, source))
            new = np.ones(n, dtype=bool)
            new[1:] = (source[order][1:] != source[order][:-1]) | (
                step[order][1:] != step[order][:-1]
            )
            group = np.empty(n, dtype=np.intp)
            group[order] = np.cumsum(new) - 1
            first = order[new]
        lam, h = row.lam[:, first], step[first]
        short = powers(np.exp(lam * h), BLOCK)
        long = powers(np.exp(lam * (h * BLOCK)), max(n_blocks, 1))
        n_modes = row.n_modes
        right = np.empty((first.size, 2 * n_modes + row.degree + 1, BLOCK))
        for i in range(n_modes):
            right[:, i] = short[i].real.T
            right[:, n_modes + i] = -short[i].imag.T
        sigma = np.arange(BLOCK) * h[:, None]
        for p in range(row.degree + 1):
            right[:, 2 * n_modes + p] = sigma**p
        return cls(group=group, short=short, long=long, right=right)


@dataclass(frozen=True)
class Grid:
    """The grids of step 1 (`loadcheck.dynamics.peaks`) and their screening, chunk by chunk."""

    row: Coordinate
    tables: Tables
    step: FloatArray
    counts: IndexArray
    bound: FloatArray
    curvature: FloatArray
    third: FloatArray
    end_values: FloatArray

    def sample(self, blocks: IndexArray, search: Candidates) -> None:
        """Grid the (segment, case) pairs with blocks > 0; raise the best, screen intervals."""
        rows = mode_sum(blocks)
        cases = np.nonzero(rows)[0]
        if cases.size == 0:
            return
        order = cases[np.argsort(rows[cases], kind="stable")]
        sorted_rows = rows[order]
        total = np.cumsum(sorted_rows) * BLOCK
        start = 0
        while start < order.size:
            # at most CHUNK_POINTS points, and rows within PADDING of the chunk's first
            before = total[start] - sorted_rows[start] * BLOCK
            stop = min(int(np.searchsorted(total, before + CHUNK_POINTS, side="right")),
                       int(np.searchsorted(sorted_rows, sorted_rows[start] * PADDING,
                                           side="right")))
            chunk = order[start:max(stop, start + 1)]
            chunk = chunk[np.argsort(self.tables.group[chunk], kind="stable")]
            self._chunk(chunk, np.ascontiguousarray(np.take(blocks, chunk, axis=1).T), search)
            start = max(stop, start + 1)

    def _chunk(self, chunk: IndexArray, blocks: IndexArray, search: Candidates) -> None:
        """Evaluate the grid of a chunk of cases as one batched matrix product, then screen.

        ``blocks`` (n_chunk, S). Rows of the product are (segment, block) of a case, padded
        to the chunk's longest case; grid point j = a·B + b of a segment is row a, column b.
        """
        row, tables = self.row, self.tables
        n_chunk, n_cases, n_modes = chunk.size, row.n_cases, row.n_modes
        h = self.step[chunk]
        position, segment = np.nonzero(blocks)  # the pairs, ordered by case and segment
        case = chunk[position]
        pair = segment * n_cases + case
        pair_blocks = blocks[position, segment]
        count = self.counts.reshape(-1)[pair]
        n_rows = int(pair_blocks.sum())
        pair_first_row = np.cumsum(pair_blocks) - pair_blocks
        pair_of_row = np.repeat(np.arange(pair.size), pair_blocks)
        block_of_row = np.arange(n_rows) - pair_first_row[pair_of_row]
        case_rows = blocks.sum(axis=1)
        width = int(case_rows.max())
        row_position = position[pair_of_row]
        slot = np.arange(n_rows) - (np.cumsum(case_rows) - case_rows)[row_position]
        cell = row_position * width + slot  # the row's place in the padded product
        group = tables.group[chunk]
        row_group = group[row_position]

        # left factor: per row Re and Im of G·e^{λ a B h}, and P Taylor-shifted to a·B·h
        n_groups = tables.long.shape[2]
        amplitude = np.take(row.flat_osc, pair[pair_of_row], axis=1) * np.take(
            tables.long.reshape(n_modes, -1), block_of_row * n_groups + row_group, axis=1)
        degree = row.degree
        k_width = 2 * n_modes + degree + 1
        left = np.zeros((n_chunk * width, k_width))
        for i in range(n_modes):
            left[cell, i] = amplitude[i].real
            left[cell, n_modes + i] = amplitude[i].imag
        if degree == 0:
            left[cell, 2 * n_modes] = row.flat_poly[0, pair][pair_of_row]
        else:
            poly = np.take(np.take(row.flat_poly, pair, axis=1), pair_of_row, axis=1)  # (4, rows)
            origin = block_of_row * (BLOCK * h[row_position])
            shifted = _taylor_shift(poly, origin)
            for p in range(degree + 1):
                left[cell, 2 * n_modes + p] = shifted[p]
        magnitude = _product(left.reshape(n_chunk, width, k_width), tables.right, group)
        np.abs(magnitude, out=magnitude)  # |q| on the grid, (n_chunk, width, B)
        flat = magnitude.reshape(-1)

        # mask the points past a segment's end and the padding rows
        valid = np.minimum(count[pair_of_row] - block_of_row * BLOCK, BLOCK)
        partial = np.nonzero(valid < BLOCK)[0]
        tails = magnitude.reshape(-1, BLOCK)[cell[partial]]
        np.copyto(tails, -np.inf, where=np.arange(BLOCK)[None, :] >= valid[partial][:, None])
        magnitude.reshape(-1, BLOCK)[cell[partial]] = tails
        if n_rows < n_chunk * width:
            padding = np.ones(n_chunk * width, dtype=bool)
            padding[cell] = False
            magnitude.reshape(-1, BLOCK)[padding] = -np.inf
        row_id = np.zeros(n_chunk * width, dtype=np.intp)
        row_id[cell] = np.arange(n_rows)

        # the best grid value of each case
        top = np.argmax(magnitude.reshape(n_chunk, width * BLOCK), axis=1)
        top_flat = np.arange(n_chunk) * (width * BLOCK) + top
        top_row = row_id[top_flat // BLOCK]
        top_j = block_of_row[top_row] * BLOCK + top % BLOCK
        search.offer_distinct(chunk, segment[pair_of_row[top_row]], top_j * h,
                              flat[top_flat])

        # intervals [j·h, (j+1)·h ∧ L] that could reach the best value: an end above it
        # minus the possible gain M2·h²/8 (and the rounding slack)
        pair_h = h[position]
        threshold = search.limit(case) - (
            self.curvature.reshape(-1)[pair] * pair_h**2 / 8
            + ROUNDING * self.bound.reshape(-1)[pair]
        )
        row_threshold = np.full(n_chunk * width, np.inf)
        row_threshold[cell] = threshold[pair_of_row]
        hot = (magnitude.reshape(-1, BLOCK) > row_threshold[:, None]).reshape(-1)
        interval = hot.copy()  # by its left end: an end is hot ...
        interval[:-1] |= hot[1:]
        first_points = cell[pair_first_row] * BLOCK
        inner = first_points > 0
        interval[first_points[inner] - 1] = hot[first_points[inner] - 1]  # ... in its pair
        last_points = cell[pair_first_row + pair_blocks - 1] * BLOCK + (count - 1) % BLOCK
        end_hot = np.abs(self.end_values.reshape(-1)[pair]) > threshold
        interval[last_points[end_hot]] = True  # ... or the segment's end
        interval &= flat >= 0
        left_point = np.flatnonzero(interval)
        if left_point.size == 0:
            return
        r = row_id[left_point // BLOCK]
        i_pair = pair_of_row[r]
        j_left = block_of_row[r] * BLOCK + left_point % BLOCK
        at_end = j_left + 1 >= count[i_pair]
        right_point = np.where(at_end, left_point, left_point + 1)
        i_case, i_segment = case[i_pair], segment[i_pair]
        lam = np.take(row.omega if row.undamped else row.lam, i_case, axis=1)
        tau_a = j_left * pair_h[i_pair]
        tau_b = tau_a + pair_h[i_pair]
        if degree:
            c0, c1, c2, c3 = np.take(row.flat_poly, pair[i_pair], axis=1)
        else:
            c0 = row.flat_poly[0, pair[i_pair]]

        def derivatives(
            point: IndexArray, tau: FloatArray, which: IndexArray | slice
        ) -> tuple[FloatArray, FloatArray, FloatArray]:
            """q, q̇ and q̈ at grid points of intervals ``which``, from the tables:
            F = G·e^{λ a B h}·e^{λ b h}."""
            r = row_id[point // BLOCK]
            f = np.take(amplitude, r, axis=1) * np.take(
                tables.short.reshape(n_modes, -1), point % BLOCK * n_groups + row_group[r],
                axis=1)
            lam_w = lam if isinstance(which, slice) else np.take(lam, which, axis=1)
            if row.undamped:
                value, slope, bend = undamped_orders(f.real, f.imag, lam_w, 2)
            else:
                value = mode_sum(f.real)
                f = f * lam_w
                slope = mode_sum(f.real)
                bend = mode_sum((f * lam_w).real)
            value += c0[which]
            if degree:
                k1, k2, k3 = c1[which], c2[which], c3[which]
                value += tau * (k1 + tau * (k2 + tau * k3))
                slope += k1 + tau * (2 * k2 + tau * 3 * k3)
                bend += 2 * k2 + tau * 6 * k3
            return value, slope, bend

        value_a, slope_a, bend_a = derivatives(left_point, tau_a, slice(None))
        # a right end that is the next interval's left end is known already
        shared = np.zeros(left_point.size, dtype=bool)
        shared[:-1] = (left_point[1:] == right_point[:-1]) & ~at_end[:-1]
        value_b, slope_b, bend_b = np.empty_like(tau_a), np.empty_like(tau_a), np.empty_like(tau_a)
        value_b[:-1][shared[:-1]] = value_a[1:][shared[:-1]]
        slope_b[:-1][shared[:-1]] = slope_a[1:][shared[:-1]]
        bend_b[:-1][shared[:-1]] = bend_a[1:][shared[:-1]]
        own = np.nonzero(~shared & ~at_end)[0]
        value_b[own], slope_b[own], bend_b[own] = derivatives(right_point[own], tau_b[own], own)
        ends = np.nonzero(at_end)[0]
        if ends.size:
            e_case, e_segment = i_case[ends], i_segment[ends]
            length = row.length[e_segment, e_case]
            _, slope_b[ends], bend_b[ends] = row.at(e_case, e_segment, length, 2)
            value_b[ends] = self.end_values[e_segment, e_case]
            tau_b[ends] = length
        screen(i_case, i_segment,
               (tau_a, tau_b, value_a, value_b, slope_a, slope_b, bend_a, bend_b),
               self.curvature, self.third, search)


def _product(left: FloatArray, right: FloatArray, group: IndexArray) -> FloatArray:
    """left[c] @ right[group[c]] for each case c, ``group`` ascending.

    Where many cases share a table (a t_B sweep), one matrix product per table over all
    their rows; else one batched product (numpy loops over the cases).
    """
    starts = np.flatnonzero(np.diff(group, prepend=-1))
    n_chunk, width, k_width = left.shape
    if starts.size * GROUP_ROWS > n_chunk * width:
        return np.matmul(left, right[group])
    out = np.empty((n_chunk, width, right.shape[2]))
    for start, stop in zip(starts, [*starts[1:], n_chunk], strict=True):
        rows = slice(start, stop)
        out[rows].reshape(-1, right.shape[2])[:] = (
            left[rows].reshape(-1, k_width) @ right[group[start]]
        )
    return out


def _taylor_shift(c: FloatArray, origin: FloatArray) -> FloatArray:
    """Coefficients of P(origin + σ) in powers of σ, from those of P(τ): (4, rows)."""
    c0, c1, c2, c3 = c
    return np.stack([
        c0 + origin * (c1 + origin * (c2 + origin * c3)),
        c1 + origin * (2 * c2 + origin * 3 * c3),
        c2 + origin * 3 * c3,
        c3,
    ])


