"""swept: exact swept volumes.

``load`` a spec, ``solve`` it, and read the strata, mesh and report off the result.
"""

from swept.errors import SpecError, SweptError
from swept.model import Sweep
from swept.singular import Stratum
from swept.solve import Result, solve
from swept.spec import load

__all__ = ["Result", "SpecError", "Stratum", "Sweep", "SweptError", "load", "solve"]
