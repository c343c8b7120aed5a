"""heli_cosim: closed-loop runner for HeliController.fmu + HeliPlant.fmu over fmpy's low-level API."""

from .connections import build_connections
from .cosim import run_cosim
from .errors import MissingVariablesError, ParameterError, RunnerError
from .modelexchange import run_model_exchange
from .parameters import parse_set
from .setup import prepare

__all__ = [
    "run_cosim",
    "run_model_exchange",
    "prepare",
    "build_connections",
    "parse_set",
    "RunnerError",
    "MissingVariablesError",
    "ParameterError",
]
__version__ = "0.1.0"
