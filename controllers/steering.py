"""Open-loop steering-wheel inputs of the standard handling tests.

Each generator is a callable ``g(t)`` -> steering-wheel angle [rad], t [s] from the start of
the manoeuvre (0 before it); amplitudes are signed (positive = to the left). ``duration`` is
the time at which the input reaches its final value (or ends), where the procedure defines one.
"""
from __future__ import annotations

import math

import numpy as np


class StepSteer:
    """ISO 7401:2011 step input (5.3): a ramp at ``rate`` [rad/s] to ``amplitude``, then held.
    ``duration`` is the ramp time (the standard asks for it to be short, 0.15 s or less)."""

    def __init__(self, amplitude: float, rate: float):
        if rate <= 0:
            raise ValueError("StepSteer: rate must be positive")
        self.amplitude, self.rate = amplitude, rate
        self.duration = abs(amplitude) / rate

    def __call__(self, t: float) -> float:
        return math.copysign(min(abs(self.amplitude), self.rate * max(t, 0.0)), self.amplitude)


class RampSteer:
    """ISO 4138:2021 steady-state circular driving, constant-speed test with a slowly increasing
    steer (also FMVSS 126 S7.6's slowly increasing steer): angle ``rate`` t up to ``max_angle``
    (the sign of ``rate`` gives the direction), reached at ``duration``."""

    def __init__(self, rate: float, max_angle: float):
        if rate == 0 or max_angle <= 0:
            raise ValueError("RampSteer: rate must be non-zero and max_angle positive")
        self.rate, self.max_angle = rate, max_angle
        self.duration = max_angle / abs(rate)

    def __call__(self, t: float) -> float:
        return math.copysign(min(self.max_angle, abs(self.rate) * max(t, 0.0)), self.rate)


class Sine:
    """ISO 7401:2011 sinusoidal input (continuous sine, 5.5): amplitude sin(2 pi f t)."""

    def __init__(self, amplitude: float, frequency: float):
        self.amplitude, self.frequency = amplitude, frequency

    def __call__(self, t: float) -> float:
        return self.amplitude * math.sin(2 * math.pi * self.frequency * t) if t > 0 else 0.0


class SweptSine:
    """ISO 7401:2011 frequency response by a swept sine: a linear chirp whose instantaneous
    frequency rises from ``f_start`` to ``f_end`` [Hz] over ``duration`` [s],
    amplitude sin(2 pi (f_start t + k t^2 / 2)), k = (f_end - f_start) / duration; 0 outside."""

    def __init__(self, amplitude: float, f_start: float, f_end: float, duration: float):
        if duration <= 0:
            raise ValueError("SweptSine: duration must be positive")
        self.amplitude, self.f_start, self.f_end, self.duration = amplitude, f_start, f_end, duration
        self.rate = (f_end - f_start) / duration

    def frequency(self, t: float) -> float:
        """Instantaneous frequency [Hz] at t."""
        return self.f_start + self.rate * t

    def __call__(self, t: float) -> float:
        if t < 0 or t > self.duration + 1e-9:
            return 0.0
        return self.amplitude * math.sin(2 * math.pi * (self.f_start * t + 0.5 * self.rate * t * t))


class SineWithDwell:
    """FMVSS 126 (49 CFR 571.126 S7.9) sine with dwell: a sine of ``frequency`` (0.7 Hz) and
    ``amplitude``, held ``dwell`` (500 ms) at its second peak (-amplitude, at 3/4 period), then
    the last quarter sine back to 0 at ``duration`` (completion of steer, 1/f + dwell)."""

    def __init__(self, amplitude: float, frequency: float = 0.7, dwell: float = 0.5):
        self.amplitude, self.frequency, self.dwell = amplitude, frequency, dwell
        self.duration = 1.0 / frequency + dwell

    def __call__(self, t: float) -> float:
        a, w, p = self.amplitude, 2 * math.pi * self.frequency, 1.0 / self.frequency
        if t <= 0:
            return 0.0
        if t <= 0.75 * p:
            return a * math.sin(w * t)
        if t <= 0.75 * p + self.dwell:
            return -a
        if t <= self.duration:
            return a * math.sin(w * (t - self.dwell))
        return 0.0


class Fishhook:
    """NHTSA fishhook (Forkenbrock et al., "A test track protocol for assessing light vehicle
    rollover resistance", DOT HS 809 513, 2002; Federal Register 68 FR 59250, 2003): ramp at
    ``rate`` to ``amplitude``, hold ``dwell``, counter-steer at ``rate`` to -amplitude (reached
    at ``duration`` = 3 |amplitude| / rate + dwell) and hold."""

    def __init__(self, amplitude: float, rate: float, dwell: float):
        if rate <= 0:
            raise ValueError("Fishhook: rate must be positive")
        self.amplitude, self.rate, self.dwell = amplitude, rate, dwell
        self.duration = 3 * abs(amplitude) / rate + dwell

    def __call__(self, t: float) -> float:
        a, rate = self.amplitude, self.rate
        t1 = abs(a) / rate
        if t <= t1:
            return math.copysign(rate * max(t, 0.0), a)
        if t <= t1 + self.dwell:
            return a
        return a - math.copysign(min(2 * abs(a), rate * (t - t1 - self.dwell)), a)


class JTurn(StepSteer):
    """NHTSA J-turn (DOT HS 809 513, 2002; 68 FR 59250): a ramp at ``rate`` (1000 deg/s) to
    ``amplitude`` (8 x delta(0.3 g)) and hold; ``duration`` is the ramp time."""


class RandomSteer:
    """ISO 7401:2011 random input (5.4): band-limited Gaussian noise, flat spectrum from 0 to
    ``bandwidth`` [Hz] and none above (zeroed Fourier coefficients), of rms ``amplitude_rms``
    over ``duration``, faded in and out over ``fade`` s (raised cosine) so that it starts and
    ends at 0. Deterministic for a ``seed``; pre-generated at ``sample_rate`` (default 20 x the
    bandwidth) and linearly interpolated."""

    def __init__(self, amplitude_rms: float, bandwidth: float, duration: float, seed: int = 0,
                 fade: float | None = None, sample_rate: float | None = None):
        if amplitude_rms < 0 or bandwidth <= 0 or duration <= 0:
            raise ValueError("RandomSteer: amplitude_rms >= 0, bandwidth and duration > 0 needed")
        self.amplitude_rms, self.bandwidth, self.duration, self.seed = amplitude_rms, bandwidth, duration, seed
        self.sample_rate = sample_rate or 20.0 * bandwidth
        n = int(math.ceil(duration * self.sample_rate)) + 1
        self.t = np.arange(n) / self.sample_rate
        spectrum = np.fft.rfft(np.random.default_rng(int(seed)).standard_normal(n))
        f = np.fft.rfftfreq(n, 1.0 / self.sample_rate)
        spectrum[(f > bandwidth) | (f == 0)] = 0.0
        x = np.fft.irfft(spectrum, n)
        fade = min(0.5, 0.1 * duration) if fade is None else fade
        if fade > 0:
            w = np.clip(np.minimum(self.t, self.t[-1] - self.t) / fade, 0.0, 1.0)
            x *= 0.5 * (1 - np.cos(np.pi * w))
        rms = float(np.sqrt(np.mean(x * x)))
        self.samples = x * (amplitude_rms / rms if rms > 0 else 0.0)

    def __call__(self, t: float) -> float:
        u = t * self.sample_rate
        i = int(u)
        if u <= 0 or i >= len(self.samples) - 1:
            return 0.0
        x0, x1 = self.samples[i], self.samples[i + 1]
        return float(x0 + (u - i) * (x1 - x0))


__all__ = ["StepSteer", "RampSteer", "Sine", "SweptSine", "SineWithDwell", "Fishhook", "JTurn", "RandomSteer"]
