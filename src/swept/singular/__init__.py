"""The Jacobian rank-deficiency method (paper A): faces of Q -> rank conditions -> strata."""

from swept.singular.analysis import Analysis, analyze
from swept.singular.stratum import Stratum

__all__ = ["Analysis", "Stratum", "analyze"]
