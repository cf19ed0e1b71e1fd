"""User-facing errors: each carries a message that names the file, object and field at fault."""

from __future__ import annotations


class BoxPushError(Exception):
    """An error caused by user input; the CLI prints its message without a traceback."""


class ConfigError(BoxPushError, ValueError):
    """A configuration or scene file that does not validate; holds one message per problem."""

    def __init__(self, problems: list[str], source: str | None = None):
        self.problems = list(problems)
        self.source = source
        head = f"{source}: " if source else ""
        if len(self.problems) == 1:
            super().__init__(head + self.problems[0])
        else:
            body = "\n".join(f"  - {p}" for p in self.problems)
            super().__init__(f"{head}{len(self.problems)} problems\n{body}")


class SceneGenerationError(BoxPushError, RuntimeError):
    """A generator could not produce a valid scene within its budget of tries."""


class PhysicsGuardError(BoxPushError, RuntimeError):
    """The simulation reached a non-finite state or a body left the arena."""
