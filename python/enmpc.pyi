"""Type hints of the compiled module `enmpc` (python/enmpc_python.cpp)."""
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

__version__: str
"""The project version, e.g. "0.1.0": the number `enmpc --version` prints."""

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

# A keyword of run() and Plant(): an `enmpc run` flag without the dashes ('-' written '_'), or
# settings={KEY: VALUE} for any key of a scenario file ({"controller.node_budget": 4000}).
Override = Union[float, int, str, bool, Sequence[float], Mapping[str, Union[float, int, str, bool, Sequence[float]]]]

def run(scenario: Scenario = None, **overrides: Override) -> List[RunResult]:
    """Simulate a scenario as `enmpc run` does, without writing files (ValueError on bad input).
    Always a list: one RunResult per controller, in the scenario's order (run()[0] for one)."""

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

class FcsMpcDecision(TypedDict):
    switch_state: int
    legs: Tuple[int, int, int]
    cost: float
    nodes: int
    force_reference: float
    id_reference: float
    iq_reference: float
    budget_exhausted: bool
    fault: bool

class FcsMpc:
    """The long-horizon current FCS-MPC through its C interface (include/enmpc/fcs_mpc.h);
    params are enmpc_fcs_mpc_params fields (defaults: docs/fcs_mpc.md)."""
    def __init__(self, params: Mapping[str, Any] = ...) -> None: ...
    def step(self, i_alpha: float, i_beta: float, v: float, w: float,
             lambda_alpha: float = 0.0, lambda_beta: float = 0.0) -> FcsMpcDecision: ...
    def reset(self) -> None: ...
    @property
    def Ts(self) -> float: ...
    @property
    def horizon(self) -> int: ...

class Plant:
    """A scenario's own closed loop (its machine, converter, sub-steps, reference, load and
    limits) for a controller written in Python; the same arguments as run(), one controller."""
    def __init__(self, scenario: Scenario = None, **overrides: Override) -> None: ...
    @property
    def state(self) -> Dict[str, float]:
        """The machine's own state by name, in its units: LIM i_alpha, i_beta [A], lambda_alpha,
        lambda_beta [Wb] (secondary flux), v [m/s]; induction machine i_alpha, i_beta,
        lambda_alpha, lambda_beta (rotor flux), omega_m [rad/s]; PMSM i_d, i_q [A], omega_m
        [rad/s], theta_e [rad] (its flux, psi_pm + L i, is not a state); NPC adds v_np [V]."""
    def advance(self, switch_state: int) -> bool:
        """Hold a switch state of the converter over one period under the scenario's load."""
    def reference(self, t: float) -> float: ...
    def load(self, t: float) -> float: ...
    @property
    def time(self) -> float: ...
    @property
    def Ts(self) -> float: ...
    @property
    def steps(self) -> int: ...
