"""Scenario interface: a test procedure run on a Simulator, reporting metrics."""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..sim import Recording, SimulationError, Simulator


@dataclass
class ScenarioResult:
    recording: Recording
    metrics: dict
    error: str | None = None
    note: str | None = None       # why a test ended early (e.g. rollover), not an error


class EndOfTest(Exception):
    """Raised by a procedure to end the test early with an outcome (not an error)."""


ROLLOVER_ANGLE = 1.0   # [rad]: beyond this roll angle the vehicle is rolling over and the test ends


@dataclass
class Scenario:
    """Base class: subclasses are dataclasses of their parameters (SI units) with ``procedure``."""

    name = "scenario"
    summary = ""
    control_dt: float = 0.01

    @classmethod
    def parameters(cls) -> dict[str, object]:
        return {f.name: f.default for f in dataclasses.fields(cls)}

    @classmethod
    def from_params(cls, params: dict[str, str | float]) -> "Scenario":
        fields = {f.name: f for f in dataclasses.fields(cls)}
        kwargs = {}
        for k, v in params.items():
            if k not in fields:
                raise ValueError(f"scenario {cls.name}: unknown parameter '{k}' (parameters: {', '.join(fields)})")
            if fields[k].type in ("str", str):
                kwargs[k] = str(v)
                continue
            try:
                kwargs[k] = None if v in (None, "none", "None") else float(v)
            except (TypeError, ValueError):
                raise ValueError(f"scenario {cls.name}: parameter {k} needs a number, got '{v}'") from None
        return cls(**kwargs)

    def procedure(self, sim: Simulator, progress) -> dict:
        raise NotImplementedError

    def make_road(self):
        """The road this procedure runs on (None: flat, uniform friction)."""
        return None

    def spec_changes(self) -> dict:
        """Vehicle-spec fields the procedure needs (e.g. an enveloping contact over obstacles);
        a user's own overrides of the same fields win."""
        return {}

    def road_area(self) -> tuple[float, float, float, float]:
        """Area (x0, x1, y0, y1) [m] of the road shown in the model."""
        return (-20.0, 400.0, -25.0, 25.0)

    @property
    def metrics_from_recording(self) -> bool:
        """Whether ``metrics`` can be recomputed from the logged run alone (``vtr analyze``);
        False for procedures made of several runs, whose log keeps the last one."""
        return True

    def course_lines(self, spec) -> list[np.ndarray] | None:
        """Polylines (x, y, z) [m] of the procedure's course (cone lines, reference path) for drawing."""
        return None

    def metrics(self, rec: Recording, spec, tire=None) -> dict:
        """Metrics of a logged run (also from a file: ``vtr analyze``); spec/tire of the vehicle."""
        return {}

    def run(self, sim: Simulator, progress=None) -> ScenarioResult:
        """Run the procedure; a diverging simulation ends it with an error, keeping the log so far."""
        error = note = None
        try:
            self.procedure(sim, progress)
        except SimulationError as e:
            error = str(e)
        except EndOfTest as e:
            note = str(e)
        rec = sim.recording()
        metrics = {}
        if not error:
            try:
                metrics = self.metrics(rec, sim.spec, sim.tire)
            except ValueError as e:   # a test that ended early may not support every metric
                note = f"{note}; metrics: {e}" if note else f"metrics: {e}"
        if note and "rollover" in note:
            metrics["rollover"] = 1.0
        return ScenarioResult(rec, metrics, error, note)

    def drive(self, sim: Simulator, duration: float, control, progress=None):
        """Step ``duration`` seconds with ``control(sim, dt)`` every control period, then the
        scenario's ``chassis_controller(sim, dt)`` when one is set (an ESC, an active suspension:
        any controller acting on the vehicle during the test); ends the test (EndOfTest) when the
        vehicle rolls over."""
        chassis = getattr(self, "chassis_controller", None)

        def guarded(s, dt):
            if s.kind == "full" and abs(s.vehicle_array(self._buffer)[6]) > ROLLOVER_ANGLE:
                raise EndOfTest(f"rollover at t = {s.time:.3f} s")
            control(s, dt)
            if chassis is not None:
                chassis(s, dt)
        self._buffer = np.empty(len(sim.vehicle_state_names))
        sim.run(duration, guarded, self.control_dt, progress)


__all__ = ["EndOfTest", "Scenario", "ScenarioResult"]
