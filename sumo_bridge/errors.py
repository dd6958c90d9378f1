"""The project's own error types.

Every error a user can cause derives from :class:`GcilError`; command-line entry points
catch it and print its message as one line (exit status 2) instead of a traceback.
"""


class GcilError(Exception):
    """Base class of all errors raised on purpose by gcil-sumo."""


class ConfigError(GcilError, ValueError):
    """A configuration value is out of range or of the wrong kind (names the field)."""


class NetworkError(GcilError):
    """A network file is missing, malformed, or has no usable unsignalled junction."""


class SceneError(GcilError):
    """A scene cannot be built on the given junction (missing arm or command)."""


class SumoUnavailableError(GcilError):
    """libsumo/TraCI/sumolib could not be imported."""


class SimulationError(GcilError):
    """SUMO raised while running a trial (wraps libsumo's unpicklable exception)."""


class PolicyError(ConfigError):
    """A policy returned something that is not an action (not two finite numbers)."""
