"""Exception hierarchy.

Every error raised on purpose by semisub derives from :class:`SemisubError` and from the
built-in it refines, so callers may catch either.  Messages are one line and name the field,
the offending value and what is allowed; the CLI prints them and exits with status 2.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from contextlib import contextmanager


class SemisubError(Exception):
    """Base class of all semisub errors."""


class ConfigError(SemisubError, ValueError):
    """A configuration key or value is invalid."""


class SeaStateError(SemisubError, ValueError):
    """A sea-state or partition parameter is invalid."""


class HydrodynamicsError(SemisubError, ValueError):
    """Hydrodynamic data are missing, non-finite or asked for outside their range."""


class ModelError(SemisubError, ValueError):
    """The structural or state-space model cannot be built (e.g. M not positive definite)."""


class ModalError(SemisubError, ArithmeticError):
    """The eigenvalue problem is defective or too ill-conditioned for a modal basis."""


class DesignError(SemisubError, ValueError):
    """A controller or observer design request cannot be met."""


class OutputError(SemisubError, OSError):
    """An output path that cannot be written (checked before any computation)."""


class TurbineError(SemisubError, ValueError):
    """A rotor table, a controller's schedule, an operating point or a controller library that cannot be had."""


class SimulationError(SemisubError, ValueError):
    """A simulation parameter is invalid (sampling interval, integrator, duration)."""


@contextmanager
def keyed(**keys: str) -> Iterator[None]:
    """Name configuration keys in the errors of the numerics called inside the block.

    The numerics name their own parameters (``time_step = 5 s is not allowed …``); the
    orchestration, which knows where each value came from, maps them back:
    ``with keyed(time_step="simulation.time_step"): …`` turns that message into
    ``simulation.time_step = 5 s is not allowed …``.  The first whole-word occurrence of each
    parameter before the message's first ": " is replaced; the error keeps its class.
    """
    try:
        yield
    except SemisubError as exc:
        msg = str(exc)
        # a message names its parameter before its explanation: only the part before the first ": "
        # is searched, so that a reader's own words after it ("Unknown file format …") stay its own
        head, sep, tail = msg.partition(": ")
        new = head
        for param, key in keys.items():
            new = re.sub(rf"(?<![\w.]){re.escape(param)}(?![\w.])", key, new, count=1)
        if new == head:
            raise
        raise type(exc)(new + sep + tail) from None
