"""Type hints of the compiled module `enmpc` (python/enmpc_python.cpp)."""
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

Scenario = Union[None, str, "os.PathLike[str]", Mapping[str, Any]]

class RunResult(TypedDict):
    label: str
    summary: Dict[str, Any]
    trace: Dict[str, npt.NDArray[np.float64]]

class Decision(TypedDict):
    switch_state: int
    legs: Tuple[int, int, int]
    cost: float
    nodes: int
    limits_hit: bool
    budget_exhausted: bool
    fault: bool

def run(scenario: Scenario = None, **overrides: Union[float, int, str]) -> Union[RunResult, List[RunResult]]:
    """Simulate a scenario as `enmpc run` does, without writing files (ValueError on bad input)."""

class Controller:
    """ENMPC through the C interface; params are enmpc_params fields (defaults: the paper's)."""
    def __init__(self, params: Mapping[str, Any] = ...) -> None: ...
    def step(self, i_alpha: float, i_beta: float, v: float, w: Union[float, Sequence[float]],
             lambda_alpha: float = 0.0, lambda_beta: float = 0.0,
             load_force: float = 0.0) -> Decision: ...
    def reset(self, previous: int = 6, integral_error: float = 0.0) -> None: ...
    @property
    def reference_times(self) -> List[int]: ...
    @property
    def Ts(self) -> float: ...
    @property
    def control_horizon(self) -> int: ...

class Plant:
    """A scenario's simulated LIM, reference and load (same arguments as run())."""
    def __init__(self, scenario: Scenario = None, **overrides: Union[float, int, str]) -> None: ...
    @property
    def state(self) -> Dict[str, float]: ...
    def advance(self, switch_state: int, load_force: float) -> bool: ...
    def reference(self, t: float) -> float: ...
    def load(self, t: float) -> float: ...
    @property
    def Ts(self) -> float: ...
    @property
    def steps(self) -> int: ...
