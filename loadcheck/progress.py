"""Progress of a long run on stderr, only where someone watches (a terminal).

Shown once a run has taken longer than `DELAY_S`; nothing when stderr is not a terminal
or with ``--quiet``. The bar is tqdm's (imported only when it is shown).
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Callable, Iterator

DELAY_S = 1.0


@contextlib.contextmanager
def progress_bar(quiet: bool = False) -> Iterator[Callable[[int, int], None] | None]:
    """A callback (cases done, cases in all) that updates a bar, or None if none is shown."""
    if quiet or not sys.stderr.isatty():
        yield None
        return
    from tqdm import tqdm

    bar = None

    def update(done: int, total: int) -> None:
        nonlocal bar
        if bar is None:
            bar = tqdm(total=total, unit="case", file=sys.stderr, delay=DELAY_S,
                       desc="loadcheck", leave=False, dynamic_ncols=True)
        bar.update(done - bar.n)

    try:
        yield update
    finally:
        if bar is not None:
            bar.close()
