"""Planning again and again in one process, as the execution monitor re-plans.

A `Session` is a planner for one request after another: each call is `plan(model, ...)` with the
session's planner, configuration and time limit, and as soon as a call ends the planner's
process for the next one is started (ENHSP's JVM, waiting for its problem: no CPU, its memory),
so a re-plan pays neither Python's start nor an import nor the planner's start-up. Close the
session (or leave its with-block) to stop the waiting process; at exit it is stopped anyway.
Use a session from one thread.
"""

from __future__ import annotations

from contextlib import ExitStack
from types import TracebackType

from kitcomp.model import Compiled, PlanResult
from kitcomp.planning.engine import Formulation


class Session:
    """`session(model)` plans `model`; see the module docstring."""

    def __init__(self, planner: str = "enhsp", configuration: str | None = None,
                 timeout: float | None = None, *, formulation: Formulation = "lifted") -> None:
        self.planner, self.configuration, self.timeout = planner, configuration, timeout
        self.formulation: Formulation = formulation
        self._ready = ExitStack()
        self._start()

    def _start(self) -> None:
        from kitcomp.planning import starting

        self._ready = ExitStack()
        self._ready.enter_context(starting(self.planner, self.configuration, self.formulation))

    def __call__(self, model: Compiled) -> PlanResult:
        from kitcomp.planning import plan

        try:
            return plan(model, self.planner, self.configuration, self.timeout,
                        formulation=self.formulation)
        finally:
            self._ready.close()
            self._start()

    def close(self) -> None:
        """Stop the process waiting for the next request."""
        self._ready.close()

    def __enter__(self) -> Session:
        return self

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 trace: TracebackType | None) -> None:
        self.close()
