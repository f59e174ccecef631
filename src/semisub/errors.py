"""Exception hierarchy.

Every error raised on purpose by semisub derives from :class:`SemisubError` and from the
built-in it refines, so callers may catch either.  Messages are one line and name the field,
the offending value and what is allowed; the CLI prints them and exits with status 2.
"""

from __future__ import annotations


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


class SimulationError(SemisubError, ValueError):
    """A simulation parameter is invalid (sampling interval, integrator, duration)."""
