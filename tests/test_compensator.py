"""Lead-lag compensator: closed-form phase lead, DC and high-frequency gains, scipy reference."""
import math

import numpy as np
import pytest
from scipy import signal

from controllers import LeadLag


def _response(c, u):
    c.reset()
    return np.array([c(float(e)) for e in u])


def test_max_phase_lead_closed_form_and_measured():
    z, p, dt = 2.0, 20.0, 1e-4
    c = LeadLag(3.0, z, p, dt)
    assert c.frequency_of_max_phase == pytest.approx(math.sqrt(40.0))
    assert c.max_phase_lead == pytest.approx(math.asin(18.0 / 22.0))   # 54.9 deg
    w = c.frequency_of_max_phase
    t = np.arange(0.0, 6.0, dt)
    y = _response(c, np.sin(w * t))
    late = t > 3.0                      # transient (pole 20 rad/s) long gone
    basis = np.column_stack([np.sin(w * t[late]), np.cos(w * t[late])])
    (a, b), *_ = np.linalg.lstsq(basis, y[late], rcond=None)
    assert math.degrees(math.atan2(b, a)) == pytest.approx(math.degrees(c.max_phase_lead), abs=1.0)
    # |C(j w)| at sqrt(z p): gain sqrt(p / z)
    assert math.hypot(a, b) == pytest.approx(3.0 * math.sqrt(p / z), rel=1e-3)


def test_lag_has_negative_phase():
    assert LeadLag(1.0, 10.0, 1.0, 1e-3).max_phase_lead == pytest.approx(-math.asin(9.0 / 11.0))


def test_dc_and_high_frequency_gain():
    c = LeadLag(2.5, 1.0, 8.0, 1e-3)
    y = _response(c, np.ones(20000))             # 20 s step: pole 8 rad/s settled
    assert y[-1] == pytest.approx(2.5, rel=1e-9)
    y = _response(c, (-1.0) ** np.arange(5000))  # Nyquist: Tustin maps s = inf to z = -1
    assert abs(y[-1]) == pytest.approx(2.5 * 8.0, rel=1e-9)


def test_step_response_matches_scipy():
    gain, z, p, dt = 1.7, 3.0, 30.0, 1e-3
    c = LeadLag(gain, z, p, dt)
    t = np.arange(0.0, 1.0, dt)
    u = np.ones_like(t)
    y = _response(c, u)
    num, den, _ = signal.cont2discrete(([gain / z, gain], [1.0 / p, 1.0]), dt, method="bilinear")
    _, yd = signal.dlsim((np.ravel(num), den, dt), u)
    np.testing.assert_allclose(y, yd.ravel(), rtol=1e-10, atol=1e-12)
    # and the continuous system: Tustin's step response is the continuous one half a step later
    _, yc, _ = signal.lsim(([gain / z, gain], [1.0 / p, 1.0]), u, t)
    np.testing.assert_allclose(y[:-1], 0.5 * (yc[:-1] + yc[1:]), rtol=5e-4)
    assert yc[0] == pytest.approx(gain * p / z)     # the initial jump: the high-frequency gain
