"""Each shipped vehicle against the figures published for the real vehicle (its spec's
[published] table: value and tolerance, or a class range, with the source), measured on the
model: the static figures from the spec, the dynamic ones by the procedures
(vtr_env.scenarios.figures: ISO 4138 steady-state circle, 100-0 km/h braking with ABS, 0-100
km/h). A figure the model does not meet is listed in the spec with the reason."""
import pytest

from vtr_env.scenarios import Fishhook, JTurn, SineWithDwell
from vtr_env.scenarios.figures import compare, measure_figures, steady_state_figures
from vtr_env.sim import Simulator
from vtr_env.vehicles import get_vehicle, vehicle_names
from vtr_env.vehicles.spec import FIGURES


@pytest.mark.parametrize("name", vehicle_names())
def test_every_vehicle_lists_every_figure_with_its_source(name):
    """A real vehicle lists every figure; a generic one (no real car's figures apply) lists none
    and says so in sources.published."""
    spec = get_vehicle(name)
    if not spec.published:
        assert spec.sources.get("published", "").startswith("none: "), f"{name}: no [published] table and no reason"
        return
    assert set(spec.published) == set(FIGURES), f"{name}: figures missing: {set(FIGURES) - set(spec.published)}"
    for fig in spec.published.values():
        assert fig.source and (fig.unmatched or fig.value is not None or fig.low is not None)


@pytest.mark.slow
@pytest.mark.parametrize("name", [n for n in vehicle_names() if get_vehicle(n).published])
def test_published_figures(name):
    spec = get_vehicle(name)
    rows = compare(spec, measure_figures(spec, [k for k, f in spec.published.items() if not f.unmatched]))
    failed = [f"{k} = {x:.4g} (published {want})" for k, x, want, ok in rows if not ok]
    assert not failed, f"{name}: " + "; ".join(failed)


PASSENGER_CARS = [n for n in vehicle_names() if n not in ("hmmwv", "fsae")]   # not the military truck or the racing car


@pytest.mark.slow
@pytest.mark.parametrize("name", PASSENGER_CARS)
def test_passenger_cars_slide_before_they_tip(name):
    """ISO 4138 circle to the limit, FMVSS 126 sine with dwell at 6.5 A (A from the bicycle model),
    NHTSA fishhook and J-turn on a flat dry road: no rollover (the limit is the tires' friction)."""
    spec = get_vehicle(name)
    steady, note = steady_state_figures(spec)
    assert note is None or "rollover" not in note
    for sc in (SineWithDwell(scale=6.5), Fishhook(), JTurn()):
        res = sc.run(Simulator(spec))
        assert res.error is None and "rollover" not in (res.note or ""), f"{name} {sc.name}: {res.note}"


def test_load_range_limit_and_friction_scaling_of_a_tire_file():
    """The Formula Student car's tire spec (FSAE_Defaults.tir): max_load lowers the file's FZMAX,
    so the forces above it are those at it (MF convention) and the fit's Kxk, which changes sign
    at Fz = 1625 N (Fz (PKX1 + PKX2 dfz) = Fz (50 - 80 dfz)), stays positive everywhere (no
    TireFitWarning); friction_scale_x/_y multiply LMUX/LMUY, so the peak forces scale with them."""
    import warnings
    import numpy as np
    from vtr_env.tire import make_tire
    from vtr_env.tire.mf import TireFitWarning
    spec = get_vehicle("fsae").tire
    with warnings.catch_warnings():
        warnings.simplefilter("error", TireFitWarning)
        tire = make_tire(spec)
    assert tire.unphysical_loads() == []
    assert tire.longitudinal_stiffness(1200.0) > 0 and tire.longitudinal_stiffness(3000.0) == tire.longitudinal_stiffness(1200.0)
    with pytest.warns(TireFitWarning, match="Kxk <= 0 above 16"):
        free = make_tire(spec.model_copy(update={"max_load": None, "friction_scale_x": 1.0, "friction_scale_y": 1.0}))
    assert free.longitudinal_stiffness(1625.0 + 10.0) < 0 < free.longitudinal_stiffness(1625.0 - 10.0)
    kappa, alpha = np.linspace(0.0, 0.4, 401), np.linspace(0.0, 0.4, 401)
    for fz in (466.0, 1000.0):
        fx = tire.steady_state(fz, kappa, 0.0, 0.0, 15.0)[:, 0].max() / free.steady_state(fz, kappa, 0.0, 0.0, 15.0)[:, 0].max()
        fy = (np.abs(tire.steady_state(fz, 0.0, alpha, 0.0, 15.0)[:, 1]).max()
              / np.abs(free.steady_state(fz, 0.0, alpha, 0.0, 15.0)[:, 1]).max())
        assert fx == pytest.approx(spec.friction_scale_x, rel=0.02) and fy == pytest.approx(spec.friction_scale_y, rel=0.02)
    above = tire.steady_state(np.array([1200.0, 2000.0]), 0.05, 0.02, 0.0, 15.0)
    np.testing.assert_allclose(above[1, :2], above[0, :2], rtol=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_suv_fishhook_at_50_mph_lifts_no_two_wheels(direction):
    """The SUV's spec ([sources] rollover) states what is known of its class in NHTSA's fishhook
    (NCAP Fishhook Maneuver Test Procedure: 6.5 x delta(0.3 g), entrance speeds up to 50 mph):
    most SUVs rated did not tip up (two-wheel lift), and an SUV whose tire friction (about 0.93)
    is below its static stability factor (1.17) slides before it tips. At the procedure's highest
    entrance speed, left-right and right-left: no two-wheel lift, no rollover, and the peak
    lateral acceleration stays below SSF x g (the quasi-static tipping threshold)."""
    from vtr_env.scenarios.figures import static_figures
    spec = get_vehicle("suv")
    res = Fishhook(speed=50 * 0.44704, scale=6.5, direction=direction).run(Simulator(spec))
    assert res.error is None and "rollover" not in (res.note or ""), res.note
    m = res.metrics
    assert m["two_wheel_lift_time"] == 0.0
    assert m["peak_lateral_acceleration"] < static_figures(spec)["static_stability_factor"] * 9.80665
