"""Bad arguments raise ValueError naming the argument."""

from __future__ import annotations

import math

import numpy as np
import pytest

from solver import MAX_STEPS, daf_spectrum, find_resonance, simulate, sweep

BASE = dict(EI=1e10, rhoA=1e4, span=20.0, n_axles=15, spacing=6.0, axle_mass=2e4)


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("EI", 0.0),
        ("EI", -1.0),
        ("EI", math.nan),
        ("EI", math.inf),
        ("EI", "x"),
        ("rhoA", 0.0),
        ("rhoA", math.nan),
        ("span", -20.0),
        ("spacing", 0.0),
        ("axle_mass", 0.0),
        ("axle_mass", math.nan),
        ("n_axles", 0),
        ("n_axles", -3),
        ("n_axles", 2.5),
        ("n_modes", 0),
        ("n_modes", 51),
        ("n_modes", 3.5),
        ("damping", -0.01),
        ("damping", math.nan),
        ("damping", 1.5),
        ("model", "beam"),
        ("steps_per_period", 2),
        ("speed", 0.0),
        ("speed", math.nan),
        ("tail_periods", -1.0),
    ],
)
def test_simulate_bad_argument(key, value):
    kw = dict(BASE, speed=30.0)
    kw[key] = value
    with pytest.raises(ValueError, match=key):
        simulate(**kw)


@pytest.mark.parametrize(
    "speeds", [np.array([]), np.array([30.0, -1.0]), np.array([np.nan]), [0.0]]
)
def test_sweep_bad_speeds(speeds):
    with pytest.raises(ValueError, match="speeds"):
        sweep(**BASE, speeds=speeds)
    with pytest.raises(ValueError, match="speeds"):
        daf_spectrum(**BASE, speeds=speeds)


@pytest.mark.parametrize(
    ("kw", "name"),
    [
        (dict(v_min=0.0, v_max=10.0), "v_min"),
        (dict(v_min=10.0, v_max=5.0), "v_max"),
        (dict(v_min=5.0, v_max=10.0, rtol=0.0), "rtol"),
        (dict(v_min=5.0, v_max=math.nan), "v_max"),
    ],
)
def test_find_resonance_bad_arguments(kw, name):
    with pytest.raises(ValueError, match=name):
        find_resonance(**BASE, **kw)


def test_step_cap():
    # 50 modes at a crawling speed would need far more than MAX_STEPS steps
    with pytest.raises(ValueError, match="MAX_STEPS"):
        simulate(**dict(BASE, n_modes=50), speed=0.01)
    assert MAX_STEPS >= 1_000_000


def test_keyword_only():
    with pytest.raises(TypeError):
        simulate(1e10, 1e4, 20.0, 15, 6.0, 2e4, 30.0)  # noqa


def test_oscillator_needs_stiffness():
    with pytest.raises(ValueError, match="suspension_stiffness"):
        simulate(**BASE, speed=30.0, model="oscillator")
    with pytest.raises(ValueError, match="suspension_stiffness"):
        simulate(**BASE, speed=30.0, model="oscillator", suspension_stiffness=-1.0)
    with pytest.raises(ValueError, match="suspension_damping"):
        simulate(
            **BASE,
            speed=30.0,
            model="oscillator",
            suspension_stiffness=1e6,
            suspension_damping=-1.0,
        )
