"""The scenario file format: :class:`Scenario`, validated by pydantic, cross-checked physically.

A scenario is one YAML mapping (see DESIGN.md and ``robotarena schema`` for the JSON Schema).
Units are SI; world frame: x right, y up, origin at the arena's lower-left corner, theta
CCW from +x. Load files with :func:`robotarena.scenarios.loader.load_scenario`, which
returns the resolved form (groups expanded, every default filled in).

>>> s = Scenario.model_validate({"name": "one", "arena": {"size": [2, 2]},
...                              "robots": [{"name": "r", "start": [1, 1, 0],
...                                          "path": [[1.5, 1.5]]}]})
>>> [r.mass for r in s.robots_resolved()]
[1.0]
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Field, PrivateAttr, Strict, model_validator

from robotarena.scenarios import limits
from robotarena.scenarios.checking.budget import check_budget
from robotarena.scenarios.checking.checks import (
    CrossCheckError,
    Problem,
    check_robots,
    check_sensors,
    check_timing,
    robot_count_problem,
)
from robotarena.scenarios.parts.components import (
    AngularSpeedConfig,
    ArenaConfig,
    BoxObstacle,
    CircleObstacle,
    ControlConfig,
    GroupEntry,
    LinearSpeedConfig,
    MotionConfig,
    Name,
    Obstacle,
    PIDConfig,
    PolarConfig,
    PolygonObstacle,
    Positive,
    RecordConfig,
    RenderConfig,
    RobotDefaults,
    RobotEntry,
    RobotOrGroup,
    SegmentObstacle,
    SpeedProfileConfig,
    StrictModel,
)
from robotarena.scenarios.parts.fields import described
from robotarena.scenarios.parts.resolve import (
    GroupExpansionError,
    Placed,
    ResolvedRobot,
    resolve_entries,
)
from robotarena.scenarios.tasks import Problem as TaskProblem
from robotarena.scenarios.tasks import apply_tasks, idle_problem
from robotarena.scenarios.text.writer import dump_scenario

__all__ = [
    "AngularSpeedConfig",
    "ArenaConfig",
    "BoxObstacle",
    "CircleObstacle",
    "ControlConfig",
    "GroupEntry",
    "LinearSpeedConfig",
    "MotionConfig",
    "Obstacle",
    "PIDConfig",
    "PolarConfig",
    "PolygonObstacle",
    "RecordConfig",
    "RenderConfig",
    "ResolvedRobot",
    "RobotDefaults",
    "RobotEntry",
    "Scenario",
    "SegmentObstacle",
    "SpeedProfileConfig",
]




class Scenario(StrictModel):
    """A complete scenario: timing (s), arena, robot defaults, robots or groups, outputs.

    ``dt`` is the physics and (unless ``control_dt`` is set, an integer multiple of ``dt``)
    control step; ``duration`` the hard stop; ``seed`` drives every random choice.
    """

    name: Name = described("Scenario name, used in outputs and the run directory's name")
    description: str = described("What the scenario shows, in words", "", "")
    dt: Annotated[float, Strict(), Field(ge=limits.MIN_DT, le=limits.MAX_DT)] = described(
        "Physics step", "s", 0.001)
    control_dt: Positive | None = described(
        "Control period, an integer multiple of dt (null: every physics step)", "s", None)
    duration: Positive = described("Simulated time at which the run stops", "s", 20.0)
    end: Literal["all_done", "duration"] = described(
        "When the run stops before duration: all_done (when every robot is done) or "
        "duration (never earlier)", "", "all_done")
    seed: Annotated[int, Strict(), Field(ge=0)] = described(
        "Seed of every random choice (random goals, sensor noise, controller rngs)", "", 0)
    arena: ArenaConfig = described("The walled rectangle and its obstacles")
    defaults: RobotDefaults = described(
        "What every robot starts from; a robot or group overrides keys", "",
        default_factory=RobotDefaults)
    robots: Annotated[list[RobotOrGroup], Field(min_length=1, max_length=limits.MAX_ROBOTS)] = (
        described("Robots (entries with name) and groups (entries with group), in order"))
    record: RecordConfig = described("What is recorded into trajectory.parquet", "",
                                     default_factory=RecordConfig)
    render: RenderConfig = described("How frames and videos look", "",
                                     default_factory=RenderConfig)
    _placed_cache: list[Placed] | None = PrivateAttr(default=None)
    _task_problems: list[TaskProblem] = PrivateAttr(default_factory=list)
    _source: tuple[dict[str, Any], str] | None = PrivateAttr(default=None)
    _controller_sources: dict[str, str] = PrivateAttr(default_factory=dict)
    _trust: bool | None = PrivateAttr(default=None)
    _origins: list[tuple[str, bool]] | None = PrivateAttr(default=None)

    @model_validator(mode="before")
    @classmethod
    def _count_robots_first(cls, data: object) -> object:
        # before pydantic validates (and the groups expand) every one of 10^7 robots
        problem = robot_count_problem(data.get("robots") if isinstance(data, dict) else None)
        if problem is not None:
            raise CrossCheckError([problem])
        return data

    @model_validator(mode="after")
    def _cross_check(self) -> Scenario:
        problems = check_timing(self.dt, self.control_dt, self.duration, self.record.rate)
        try:
            placed = self._placed()
        except GroupExpansionError as exc:
            raise CrossCheckError([*problems, Problem(exc.path, exc.message)]) from exc
        problems += [Problem(p.path, p.message) for p in self._task_problems]
        problems += check_robots(placed, self.robots, self.arena, self.dt)
        problems += check_sensors(placed, self.defaults, self.robots, self.control_period,
                                  self.record.sensors, self.render)
        problems += check_budget(placed, self.robots)
        idle = idle_problem(placed) if not problems else None
        if idle is not None:
            problems.append(Problem(idle.path, idle.message))
        if problems:
            raise CrossCheckError(problems)
        return self

    def _placed(self) -> list[Placed]:
        # The model is frozen, so its expansion never changes: resolve it once.
        if self._placed_cache is None:
            placed = resolve_entries(self.defaults, self.robots, self.arena.size, self.seed)
            self._placed_cache, self._task_problems = apply_tasks(placed, self.robots,
                                                                  self.arena)
        return self._placed_cache

    @property
    def control_every(self) -> int:
        """Physics steps per control update (``control_dt / dt``; 1 without control_dt)."""
        if self.control_dt is None:
            return 1
        return round(self.control_dt / self.dt)

    @property
    def control_period(self) -> float:
        """The control step, s (``control_dt`` or ``dt``)."""
        return self.dt if self.control_dt is None else self.control_dt

    def __eq__(self, other: object) -> bool:
        """Equal when every field is: where a scenario was loaded from does not count."""
        if not isinstance(other, Scenario):
            return NotImplemented
        return self.__dict__ == other.__dict__

    __hash__ = None  # type: ignore[assignment]  # fields hold lists: not hashable

    @property
    def source(self) -> tuple[dict[str, Any], str] | None:
        """The raw data this scenario was loaded from and its label (file path), if known.

        Set by the loader; :func:`robotarena.scenarios.loader.with_overrides` starts from it,
        so ``defaults.mass`` or a group's ``count`` can still be changed after loading.
        """
        return self._source

    @property
    def controller_sources(self) -> dict[str, str]:
        """The text of each controller file (absolute path -> text) as read when loading.

        Set by the loader; a run loads its controllers from this text, so a file edited
        after loading does not change the run, and a sweep task carries it to workers.
        """
        return self._controller_sources

    @property
    def trust(self) -> bool | None:
        """Whether the code this scenario names may be imported when it runs: the loader's
        ``trust`` (None: the ``ROBOTARENA_TRUST`` environment variable decides)."""
        return self._trust

    def robot_origins(self) -> list[tuple[str, bool]]:
        """Per robot (scenario order): the entry it was written in (``robots[2]``) and whether
        that entry is a group, as the user wrote the file (kept through :meth:`resolved`)."""
        if self._origins is None:
            self._origins = [(p.source, isinstance(self.robots[_entry_index(p.source)],
                                                   GroupEntry)) for p in self._placed()]
        return self._origins

    def robots_resolved(self) -> list[ResolvedRobot]:
        """Every robot in scenario order: groups expanded, defaults merged, colours chosen."""
        return [p.robot for p in self._placed()]

    def resolved_dict(self) -> dict[str, Any]:
        """The scenario as plain data with every default filled in and groups expanded."""
        return self._plain(None)

    def _plain(self, dumps: dict[int, Any] | None) -> dict[str, Any]:
        # dumps: see ResolvedRobot.to_entry (robots sharing a model share its plain data)
        data = self.model_dump(mode="json", exclude={"robots"})
        data["robots"] = [robot.to_entry(dumps) for robot in self.robots_resolved()]
        ordered = {key: data[key] for key in type(self).model_fields}
        return ordered

    def resolved(self) -> Scenario:
        """This scenario in resolved form (only plain, complete robot entries).

        Equal to ``Scenario.model_validate(self.resolved_dict())``, but assembled from this
        scenario's validated and checked parts instead of validating and checking every
        robot a second time (which took seconds for 10,000 robots).
        """
        placed = self._placed()
        names = list(RobotEntry.model_fields)
        entries = []
        for p in placed:
            values = p.robot.entry_fields(names)
            if values is None:  # a field the resolved robot does not carry: validate
                out = Scenario.model_validate(self.resolved_dict())
                out._controller_sources = self._controller_sources
                out._trust = self._trust
                out._origins = self.robot_origins()
                return out
            entries.append(RobotEntry.model_construct(**values))
        fields = {name: getattr(self, name) for name in type(self).model_fields}
        fields["robots"] = entries
        result = Scenario.model_construct(**fields)
        result._placed_cache = [Placed(p.robot, f"robots[{k}]") for k, p in enumerate(placed)]
        result._controller_sources = self._controller_sources
        result._trust = self._trust
        result._origins = self.robot_origins()
        return result

    def to_yaml(self) -> str:
        """The resolved scenario as YAML; loading it gives an equal, resolved Scenario."""
        # the robots of a group share their control and sensors data (written, then dropped)
        return dump_scenario(self._plain({}))


def _entry_index(source: str) -> int:
    """``k`` of a robot's source ``robots[k]``."""
    return int(source[len("robots[") : -1])
