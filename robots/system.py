"""The slides' ``RoboticSystem`` base class, so their examples run as written."""

from __future__ import annotations

from abc import ABC, abstractmethod


class RoboticSystem(ABC):
    """A discrete-time system stepped at a fixed period.

    ``t`` starts at 0 s; :meth:`step` calls :meth:`run`, advances ``t`` by
    ``delta_t`` (s) and returns what :meth:`run` returned (False means stop).

    >>> class Counter(RoboticSystem):
    ...     def __init__(self) -> None:
    ...         super().__init__(0.5)
    ...         self.calls = 0
    ...     def run(self) -> bool:
    ...         self.calls += 1
    ...         return self.calls < 3
    >>> c = Counter()
    >>> while c.step():
    ...     pass
    >>> c.calls, c.t
    (3, 1.5)
    """

    def __init__(self, delta_t: float) -> None:
        if not delta_t > 0:
            raise ValueError(f"RoboticSystem.delta_t must be > 0 s, got {delta_t!r}")
        self.delta_t = float(delta_t)
        self.t = 0.0

    @abstractmethod
    def run(self) -> bool:
        """One control period; return False to stop."""

    def step(self) -> bool:
        """Run one period and advance the clock; False means the system asked to stop."""
        keep_going = self.run()
        self.t += self.delta_t
        return bool(keep_going)

    def run_until(self, duration: float) -> float:
        """Step until :meth:`run` returns False or ``duration`` (s) has passed; return ``t``."""
        while self.t < duration - 0.5 * self.delta_t and self.step():
            pass
        return self.t
