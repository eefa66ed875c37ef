"""rollover: the models of Wu, Wang & Chen (2024) for coach tripped rollover, verified.

Pure functions of numpy arrays and floats, in SI units, one module per section of the paper, plus
``param.Parameterized`` classes (:class:`Coach`, :class:`Scenario`) that hold a vehicle and a scenario.
Importing this package loads neither Panel nor HoloViews.
"""
from .coach import Coach
from .critical_speed import K1_CORRECTED, K1_UNIFORM, STANDARD_GRAVITY, critical_sliding_velocity

__version__ = "0.1.0"

__all__ = ["Coach", "critical_sliding_velocity", "K1_UNIFORM", "K1_CORRECTED", "STANDARD_GRAVITY"]
