"""How a run behaves, apart from what it computes: the one options object.

The command line (or a notebook) sets it once with ``using``; the solvers and
the long loops read ``current()``, so no ``verbose`` or ``progress`` flag is
threaded through signatures. A worker process does not inherit it: pass the
``Options`` along and call ``using`` there."""

from collections.abc import Iterable
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, replace

from .output import stop_if_interrupted


@dataclass(frozen=True)
class Options:
    verbose: bool = False  # IPOPT's own log (the CLI's -v)
    progress: bool = False  # progress bars for sweeps and multi-starts (shown on a terminal only)
    time_limit_s: float | None = None  # wall-clock limit of each NLP solve (None: none)


_CURRENT: ContextVar[Options] = ContextVar("optdesign_options", default=Options())  # noqa: B039 (frozen)


def current() -> Options:
    return _CURRENT.get()


@contextmanager
def using(options: Options | None = None, **changes):
    """Run the block under ``options`` (default: the current ones) with ``changes``."""
    token = _CURRENT.set(replace(options or current(), **changes))
    try:
        yield current()
    finally:
        _CURRENT.reset(token)


def progress(items: Iterable, desc: str, total: int | None = None) -> Iterable:
    """``items``, behind a tqdm bar when the current options ask for one."""
    if current().progress:
        from tqdm import tqdm  # only a run that shows a bar pays for the import

        items = tqdm(items, desc=desc, total=total, unit="run", leave=False, disable=None)
    return _stopping(items)


def _stopping(items: Iterable) -> Iterable:
    """``items``; a Ctrl-C that something caught stops the loop at its next step."""
    for item in items:
        stop_if_interrupted()
        yield item
