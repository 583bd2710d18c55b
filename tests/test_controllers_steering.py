"""Open-loop steering inputs: the defining numbers of each procedure's input."""
import math

import numpy as np
import pytest
from scipy import signal

from controllers.steering import Fishhook, JTurn, RampSteer, RandomSteer, Sine, SineWithDwell, StepSteer, SweptSine


def _sample(g, t):
    return np.array([g(float(v)) for v in t])


def test_step_steer_ramp_and_hold():
    g = StepSteer(-0.5, 4.0)                  # ramp at 4 rad/s to -0.5 rad
    assert g.duration == pytest.approx(0.125)
    assert g(0.0) == 0.0 and g(-1.0) == 0.0
    assert (g(0.1) - g(0.05)) / 0.05 == pytest.approx(-4.0)
    assert g(0.125) == pytest.approx(-0.5) and g(0.126) == -0.5 and g(10.0) == -0.5


def test_ramp_steer_rate_and_limit():
    g = RampSteer(math.radians(5.0), math.radians(180.0))   # ISO 4138 slow ramp
    assert g.duration == pytest.approx(36.0)
    assert g(10.0) == pytest.approx(math.radians(50.0))
    assert g(36.0) == pytest.approx(math.pi) and g(50.0) == pytest.approx(math.pi)
    assert RampSteer(-0.1, 1.0)(5.0) == pytest.approx(-0.5)


def test_sine_peak_and_zero():
    g = Sine(0.3, 0.5)
    assert g(0.5) == pytest.approx(0.3) and g(1.0) == pytest.approx(0.0, abs=1e-12) and g(1.5) == pytest.approx(-0.3)


def test_swept_sine_instantaneous_frequency():
    g = SweptSine(0.2, 0.1, 3.0, 30.0)
    t = np.arange(0.0, 30.0, 1e-4)
    x = _sample(g, t)
    assert np.abs(x).max() == pytest.approx(0.2, rel=1e-4)
    crossings = t[1:][np.diff(np.signbit(x)) != 0]
    half = np.diff(crossings)               # half periods
    mid = 0.5 * (crossings[1:] + crossings[:-1])
    f_inst = 1.0 / (2.0 * half)
    expected = 0.1 + (3.0 - 0.1) / 30.0 * mid
    np.testing.assert_allclose(f_inst[2:], expected[2:], rtol=0.01)
    assert g.frequency(30.0) == pytest.approx(3.0)
    assert g(30.5) == 0.0 and g(-0.1) == 0.0


def test_sine_with_dwell_timing():
    a, f = 1.2, 0.7
    g = SineWithDwell(a, f, 0.5)              # FMVSS 126: dwell 500 ms at the second peak
    assert g.duration == pytest.approx(1 / 0.7 + 0.5)
    assert g(0.25 / f) == pytest.approx(a)
    t2 = 0.75 / f
    assert g(t2) == pytest.approx(-a)
    for t in np.linspace(t2, t2 + 0.5, 7):
        assert g(t) == pytest.approx(-a)
    assert g(t2 + 0.5 + 0.125 / f) == pytest.approx(-a * math.cos(math.pi / 4))   # back up along the sine
    assert g(g.duration) == pytest.approx(0.0, abs=1e-12) and g(g.duration + 1.0) == 0.0
    t = np.arange(0.0, g.duration, 1e-4)
    assert np.abs(np.diff(_sample(g, t))).max() < 2 * math.pi * f * a * 1e-4 * 1.001   # continuous


def test_fishhook_ramp_dwell_counter_steer():
    a, rate, dwell = 1.5, math.radians(720.0), 0.25
    g = Fishhook(a, rate, dwell)
    t1 = a / rate
    assert g(0.5 * t1) == pytest.approx(0.5 * a)
    assert g(t1) == pytest.approx(a) and g(t1 + dwell) == pytest.approx(a)
    assert (g(t1 + dwell + 0.2) - g(t1 + dwell + 0.1)) / 0.1 == pytest.approx(-rate)
    assert g.duration == pytest.approx(3 * t1 + dwell)
    assert g(g.duration) == pytest.approx(-a) and g(g.duration + 2.0) == pytest.approx(-a)
    assert Fishhook(-a, rate, dwell)(t1) == pytest.approx(-a)


def test_j_turn_rate_and_hold():
    g = JTurn(math.radians(250.0), math.radians(1000.0))
    assert g.duration == pytest.approx(0.25)
    assert g(0.1) == pytest.approx(math.radians(100.0))
    assert g(0.25) == pytest.approx(math.radians(250.0)) and g(3.0) == pytest.approx(math.radians(250.0))


def test_random_steer_rms_band_limit_and_seed():
    g = RandomSteer(0.05, 2.0, 60.0, seed=3)
    fs = 100.0
    t = np.arange(0.0, 60.0, 1.0 / fs)
    x = _sample(g, t)
    assert g(0.0) == 0.0 and g(60.0) == 0.0 and abs(g(0.01)) < 1e-3   # faded in and out
    assert np.sqrt(np.mean(g.samples ** 2)) == pytest.approx(0.05, rel=1e-9)
    assert np.sqrt(np.mean(x ** 2)) == pytest.approx(0.05, rel=0.03)    # interpolated
    f, pxx = signal.welch(x, fs, nperseg=1024)
    df = f[1] - f[0]
    total = pxx.sum() * df
    assert pxx[f > 2.4].sum() * df < 0.01 * total                      # nothing above the band
    low, high = pxx[(f > 0.3) & (f < 1.0)].mean(), pxx[(f > 1.0) & (f < 1.8)].mean()
    assert 0.6 < low / high < 1.6                                       # flat in the band
    np.testing.assert_array_equal(RandomSteer(0.05, 2.0, 60.0, seed=3).samples, g.samples)
    assert not np.allclose(RandomSteer(0.05, 2.0, 60.0, seed=4).samples, g.samples)
