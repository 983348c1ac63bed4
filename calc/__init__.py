"""bridge-check: resonance speed of a simply supported railway span crossed by moving masses.

Public API::

    from calc import check_bridge, load_input
    res = check_bridge("examples/default.yaml", confirm=False)
    res.v_res, res.alpha, res.k

Units are SI throughout (m, kg, s, N); see calc.equations for the contract. Importing calc does
not import the solver (numba, scipy), matplotlib or weasyprint: they load on first use.
"""

from calc._version import __version__
from calc.api import check_bridge
from calc.inputs import InputError, load_input
from calc.models import BridgeInput, CheckResult

__all__ = ["BridgeInput", "CheckResult", "InputError", "__version__", "check_bridge", "load_input"]
