"""Drivers and chassis controllers (policies: action = controller(observation))."""
from . import steering
from .abs import SlipControlABS
from .compensator import LeadLag
from .esc import YawRateESC
from .ev import EVController
from .estimation import FrictionEstimator, SideslipEstimator, roll_lever_of
from .path import Path, PreviewDriver, PurePursuit, StanleyController
from .pid import PID
from .speed import SpeedController
from .statespace import (ExtendedKalmanFilter, KalmanFilter, StateSpace, is_controllable, is_observable, lqr,
                         observer_gain, place_poles, with_integral_action)
from .suspension import Skyhook
from .tcs import TractionControl

__all__ = ["PID", "EVController", "FrictionEstimator", "SideslipEstimator", "roll_lever_of", "SlipControlABS", "Skyhook", "SpeedController",
           "StanleyController", "TractionControl", "YawRateESC", "StateSpace", "is_controllable", "is_observable",
           "place_poles", "lqr", "with_integral_action", "observer_gain", "KalmanFilter", "ExtendedKalmanFilter", "Path",
           "PurePursuit", "PreviewDriver", "LeadLag", "steering"]
