"""The unit fast path of calc.units: the same SI value as pint, bit for bit, and pint's messages.

The reference is pint itself (calc.units with the fast path switched off), an implementation
outside the table under test; the factors are also checked against the SI definitions written
out here.
"""

from __future__ import annotations

import random

import pytest

from calc import units


def _pint_only(value, kind, monkeypatch):
    with monkeypatch.context() as m:
        m.setattr(units, "_fast_si", lambda text, kind: None)
        return units.to_si(value, kind)


def _numbers() -> list[str]:
    rng = random.Random(20240917)
    out = ["1", "17", "25", "0.5", "13.14", "350", "2.4e7", "1.5E5", "-3", "+4.25", ".5", "7."]
    out += [f"{10 ** rng.uniform(-4, 10):.6g}" for _ in range(40)]
    out += [repr(rng.uniform(0.0, 1e4)) for _ in range(20)]
    out.append("123456789012345")  # 15 digits: still on the fast path
    return out


@pytest.mark.parametrize("unit", sorted(units.FAST_UNITS))
def test_fast_path_equals_pint(unit, monkeypatch):
    kind, _ = units.FAST_UNITS[unit]
    spellings = {unit, unit.replace("*", " * ").replace("/", " / ")}
    for num in _numbers():
        for u in spellings:
            text = f"{num} {u}"
            assert units._fast_si(text.replace(" * ", "*").replace(" / ", "/"), kind) is not None
            got = units.to_si(text, kind)
            want = _pint_only(text, kind, monkeypatch)
            assert got == want and type(got) is float, (text, got, want)


def test_factors_are_the_si_definitions():
    """The table against the SI prefixes and the tonne (1000 kg) and hour (3600 s)."""
    k, mega, giga, milli, centi = 1e3, 1e6, 1e9, 1e-3, 1e-2
    expected = {
        "m": 1.0, "mm": milli, "cm": centi, "km": k, "kg": 1.0, "g": milli, "t": 1000.0,
        "m/s": 1.0, "km/h": 1000.0 / 3600.0, "N*m^2": 1.0, "kN*m^2": k, "MN*m^2": mega,
        "GN*m^2": giga, "kg/m": 1.0, "t/m": 1000.0, "N": 1.0, "kN": k, "MN": mega, "N/m": 1.0,
        "kN/m": k, "MN/m": mega, "N/mm": 1.0 / milli, "kN/mm": k / milli, "N*s/m": 1.0,
        "kN*s/m": k, "m/s^2": 1.0,
    }  # fmt: skip
    assert set(units.FAST_UNITS) == set(expected)
    for unit, (kind, factor) in units.FAST_UNITS.items():
        assert kind in units.DIMENSIONS
        assert factor == pytest.approx(expected[unit], rel=1e-15), unit


@pytest.mark.parametrize(
    "text, kind",
    [
        ("25 kg", "length"),  # a table unit of another kind
        ("17 m", "mass"),
        ("350 km/h", "length"),
        ("25 m?", "length"),
        ("2 3 m", "length"),
        ("25 tons", "mass"),
        ("1e400 m", "length"),
        ("1" + "0" * 400 + " m", "length"),
        ("25 k N", "force"),
        ("m", "length"),
    ],
)
def test_errors_are_pints(text, kind, monkeypatch):
    with pytest.raises(ValueError) as fast:
        units.to_si(text, kind)
    with pytest.raises(ValueError) as slow:
        _pint_only(text, kind, monkeypatch)
    assert str(fast.value) == str(slow.value)


def test_long_integer_and_other_units_go_to_pint(monkeypatch):
    assert units._fast_si("1234567890123456 m", "length") is None
    for text in ("25 ft", "25 m**1", "5 m/s/s", "3 Mm", "25 kN*m", "4 t/km"):
        assert units._fast_si(text, "length") is None


def test_default_example_needs_no_registry(repo):
    from calc.inputs import load_input

    units._registry.cache_clear()
    load_input(repo / "examples" / "default.yaml")
    assert units._registry.cache_info().misses == 0
