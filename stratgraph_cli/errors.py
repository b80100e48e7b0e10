"""Exception hierarchy of stratgraph (in the style of networkx's).

Every error a user can cause derives from :class:`StratgraphError`. The CLI maps
:class:`InputError` to exit code 2 (bad usage or unreadable input) and
:class:`JobFailed` to exit code 1 (the job ran but did not succeed); no other
exception is expected to reach the user.
"""

from __future__ import annotations


class StratgraphError(Exception):
    """Base class of all stratgraph errors."""


class InputError(StratgraphError):
    """Unreadable or malformed input (a file, YAML, URDF, MCAP, JSON): exit code 2.

    The message is one line that names the file and the cause.
    """


class LanguageError(InputError):
    """A strategy source that does not compile; carries every diagnostic found."""

    def __init__(self, diagnostics: list, message: str | None = None) -> None:
        self.diagnostics = list(diagnostics)
        super().__init__(message or f"{len(self.diagnostics)} error(s) in strategy source")


class KnowledgeBaseError(InputError):
    """A knowledge-base object file that does not load or validate."""


class RobotError(InputError):
    """A robot description (robot.yaml, URDF, SRDF) that does not load or validate."""


class SceneError(InputError):
    """A scene file that does not load or does not fit the robot or knowledge base."""


class JobFailed(StratgraphError):
    """The job ran and failed (errors found, no plan found, trajectory inconsistent): exit 1."""


class PlanningFailed(JobFailed):
    """No trajectory was found; ``reason`` names the arc, node or restriction that failed."""

    def __init__(self, message: str, reason: str | None = None) -> None:
        self.reason = reason
        super().__init__(message)


class TemporallyInconsistent(JobFailed):
    """A temporal problem has no consistent assignment; ``core`` indexes its constraints."""

    def __init__(self, message: str, core: list[int] | None = None) -> None:
        self.core = list(core or [])
        super().__init__(message)
