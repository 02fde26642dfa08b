"""Named errors. Each carries a one-line message fit for the command line."""


class ISPHError(RuntimeError):
    """Base class of every error this package raises on purpose."""


class InputError(ISPHError, ValueError):
    """A parameter is non-physical or inconsistent (raised before compiling)."""


class PPESolverError(ISPHError):
    """The pressure Poisson solve failed (no convergence, breakdown)."""

    def __init__(self, msg, info=None):
        super().__init__(msg)
        self.info = info


class StrideOverflowError(ISPHError):
    """More neighbours than the strided PPE row storage can hold."""


class SimulationFault(ISPHError):
    """A NaN or an escaped particle: the run stops with the last good state."""
