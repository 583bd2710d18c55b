"""Gymnasium environments, registered as ``vtr/<Task>-v0`` on import of vtr_env (see vtr_env/__init__.py)."""
from .base import OBSERVATION, OBSERVATION_UNITS, VehicleEnv
from .sensors import Sensors
from .tasks import (ActiveSuspensionEnv, BumpEnv, DoubleLaneChangeEnv, ESCEnv, FishhookEnv, FourPostEnv, JTurnEnv,
                    LaneChangeEnv, PathFollowingEnv, RandomRoadEnv, RoadDriveEnv, ScenarioEnv, SevereLaneChangeEnv,
                    SineSteerEnv, SineWithDwellEnv, SplitMuBrakingEnv, SteadyStateCircleEnv, StepSteerEnv)

__all__ = ["OBSERVATION", "OBSERVATION_UNITS", "Sensors", "VehicleEnv", "ScenarioEnv", "PathFollowingEnv", "StepSteerEnv",
           "SineSteerEnv", "SteadyStateCircleEnv", "SineWithDwellEnv", "FishhookEnv", "JTurnEnv", "BumpEnv",
           "RandomRoadEnv", "ESCEnv", "ActiveSuspensionEnv", "SplitMuBrakingEnv", "FourPostEnv", "RoadDriveEnv",
           "LaneChangeEnv", "DoubleLaneChangeEnv", "SevereLaneChangeEnv"]
