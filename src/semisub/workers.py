"""Local worker processes for the sweep and ``evaluate``: spawned, quiet, ending with their parent,
each holding the experiment of one configuration.

A configuration travels to a worker as JSON (:func:`config_json`) and is validated there once; the
worker builds its plant and truth plant from it (:func:`worker_experiment`), reading the BEM its
parent solved and cached.  The work a worker does runs on one BLAS thread, so that a result is the
same to the last bit whichever process computed it.
"""

from __future__ import annotations

import functools
import json
from typing import Any


def config_json(cfg: Any) -> str:
    """The configuration as a worker receives it (:func:`worker_experiment`)."""
    return json.dumps(cfg.model_dump(mode="json"), sort_keys=True)


@functools.lru_cache(maxsize=1)
def worker_experiment(cfg_json: str):
    """The worker's experiment of one configuration (its plant and truth plant built once, then
    each sea state once; one configuration per worker at a time): the configuration travels to a
    worker as JSON and is validated there once."""
    from .config import config_from_dict
    from .experiment import Experiment
    from .plant import Plant

    return Experiment(Plant(config_from_dict(json.loads(cfg_json))))


def worker_pool(workers: int):
    """The local worker processes of a sweep or an evaluation: spawned (no forked BLAS or Dask state), quiet, and ending
    with their parent (:func:`_quiet_worker`)."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    return ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"), initializer=_quiet_worker)


def _quiet_worker() -> None:
    """Workers print nothing (the parent reports progress); Ctrl-C is the parent's to handle; a worker
    ends when its parent does, however the parent died (``kill -9`` included: Linux's parent-death
    signal), so a killed sweep or evaluation leaves no workers behind."""
    import logging
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _die_with_parent()
    logging.getLogger("capytaine").setLevel(logging.ERROR)
    logging.getLogger("semisub").setLevel(logging.ERROR)  # the parent said each sea state's warnings


def _die_with_parent() -> None:
    import os
    import signal
    import sys

    if sys.platform.startswith("linux"):
        import ctypes

        try:
            ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
        except (OSError, AttributeError):  # pragma: no cover - another libc
            pass
    if os.getppid() == 1:  # the parent died before the signal was armed
        os._exit(1)


def run_task(cfg_json: str, task, args: tuple) -> Any:
    """``task(experiment, *args)`` in a worker, on one BLAS thread."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):  # the plant too: its discretisation's rounding depends on the threads
        return task(worker_experiment(cfg_json), *args)


class Workers:
    """Up to ``n`` local worker processes for one experiment's independent pieces of work (each
    strategy's trade-off curve, its matches, its drag about its own loop), spawned on first use and
    ended with the ``with`` block.  With ``n`` = 1 each piece runs inline.  Either way a piece runs
    on one BLAS thread, and a worker builds its plant on one, so the numbers do not depend on where
    a piece ran, provided this process built its plant on one BLAS thread too (a test holds them
    equal to the last bit; the zero-order hold of a truth plant differs by 2e-12 between one and two
    threads, which its lightly damped loops carry to 3e-8 in an RMS).  ``task`` is a module-level function ``task(experiment, *args)``; its arguments
    and result travel by pickle."""

    def __init__(self, exp: Any, n: int) -> None:
        import os

        self.exp = exp
        self.n = max(1, min(int(n), os.cpu_count() or 1))
        self._pool = None
        self._json: str | None = None

    def __enter__(self) -> "Workers":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)
            self._pool = None

    def submit(self, task, jobs: dict[str, tuple]) -> "Pending":
        """Start the jobs in the workers (with one worker: nothing yet, they run inline when
        collected), so that this process can do other work meanwhile."""
        if self.n <= 1 or not jobs:
            return Pending(self, task, jobs, None)
        if self._pool is None:
            self._json = config_json(self.exp.cfg)
            self._pool = worker_pool(self.n)
        return Pending(self, task, jobs, {self._pool.submit(run_task, self._json, task, args): key
                                          for key, args in jobs.items()})


class Pending:
    """Jobs :meth:`Workers.submit` started: :meth:`collect` their results."""

    def __init__(self, workers: Workers, task, jobs: dict[str, tuple], futures: dict | None) -> None:
        self._workers, self._task, self._jobs, self._futures = workers, task, jobs, futures

    def collect(self, done) -> None:
        """``done(key, result)`` in this process for each job, as each finishes (inline, on one
        BLAS thread, where there are no workers)."""
        if self._futures is None:
            from threadpoolctl import threadpool_limits

            with threadpool_limits(limits=1):
                for key, args in self._jobs.items():
                    done(key, self._task(self._workers.exp, *args))
            return
        from concurrent.futures import as_completed
        from concurrent.futures.process import BrokenProcessPool

        from .errors import SimulationError

        try:
            for fut in as_completed(self._futures):
                done(self._futures[fut], fut.result())
        except BrokenProcessPool:
            raise SimulationError("a worker process died (killed, or out of memory): the pieces already finished "
                                  "are kept; run the same command again to resume") from None
        finally:
            for fut in self._futures:
                fut.cancel()
