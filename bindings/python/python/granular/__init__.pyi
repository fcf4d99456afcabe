# Type stubs of the granular package (the extension granular._granular).
from typing import Callable, Literal, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import observe as observe

__version__: str
MAX_DISKS: int
MAX_THERMALISE: float
CHECKPOINT_VERSION: int

Precision = Literal["f32", "f64", "double_double"]
FloatArray = npt.NDArray[np.float64]

class SceneError(ValueError): ...
class AdvanceError(ValueError): ...
class CheckpointError(ValueError): ...
class ObserveError(ValueError): ...

class Restitution:
    @staticmethod
    def elastic() -> Restitution: ...
    @staticmethod
    def contact_velocity(r: float) -> Restitution: ...
    @staticmethod
    def momentum_exchange(r_m: float) -> Restitution: ...
    @property
    def kind(self) -> Literal["elastic", "contact_velocity", "momentum_exchange"]: ...
    @property
    def r(self) -> float: ...
    @property
    def alpha(self) -> float: ...

class Scene:
    @staticmethod
    def lattice(
        n: int,
        rho: Optional[float] = None,
        *,
        seed: int = 0,
        thermalise: float = 0.0,
        restitution: Optional[Restitution] = None,
        tc: float = 0.0,
        precision: Precision = "f64",
        kt: float = 1.0,
        sigma: Optional[float] = None,
        mass: float = 1.0,
        diameters: Optional[FloatArray] = None,
        masses: Optional[FloatArray] = None,
        arrangement: Literal["square", "triangular"] = "square",
        box: Tuple[float, float] = (1.0, 1.0),
        cell_factor: Optional[float] = None,
        max_cells_per_disk: Optional[float] = None,
        collapse_rel: Optional[float] = None,
        collapse_limit: Optional[int] = None,
    ) -> Scene: ...
    @staticmethod
    def given(
        positions: FloatArray,
        velocities: FloatArray,
        box: Tuple[float, float],
        diameters: Union[None, float, FloatArray] = None,
        masses: Union[None, float, FloatArray] = None,
        *,
        diameter: float = 1.0,
        mass: float = 1.0,
        restitution: Optional[Restitution] = None,
        tc: float = 0.0,
        precision: Precision = "f64",
        cell_factor: Optional[float] = None,
        max_cells_per_disk: Optional[float] = None,
        collapse_rel: Optional[float] = None,
        collapse_limit: Optional[int] = None,
    ) -> Scene: ...
    @staticmethod
    def paper(seed: int = 2007) -> Scene: ...
    @property
    def box(self) -> Tuple[float, float]: ...
    @property
    def restitution(self) -> Restitution: ...
    @property
    def tc(self) -> float: ...
    @property
    def precision(self) -> Precision: ...

class CollapseInfo:
    time: float
    disks: Tuple[int, int]
    burst: int
    stall_dt: float

class Outcome:
    @property
    def kind(self) -> Literal["reached", "collapse", "budget_exhausted", "no_collisions", "stalled", "other"]: ...
    @property
    def reached(self) -> bool: ...
    @property
    def collapse(self) -> Optional[CollapseInfo]: ...
    @property
    def events(self) -> Optional[int]: ...

class Event:
    kind: Literal["collision", "cell_crossing", "invalidated", "other"]
    a: int
    b: Optional[int]

class Step:
    event: Optional[Event]
    outcome: Outcome

class Counters:
    collisions: int
    crossings: int
    invalidated: int
    rebases: int

class Simulation:
    def __init__(self, scene: Scene) -> None: ...
    def step(self) -> Step: ...
    def advance_to(
        self, t: float, max_events: Optional[int] = None, *,
        progress: Optional[Callable[[float, float], object]] = None,
    ) -> Outcome: ...
    def advance_to_bounded(
        self, t: float, max_events: int, *,
        progress: Optional[Callable[[float, float], object]] = None,
    ) -> Outcome: ...
    def advance_collisions(
        self, n: int, max_events: Optional[int] = None, *,
        progress: Optional[Callable[[int, int], object]] = None,
    ) -> Outcome: ...
    def advance_collisions_bounded(
        self, n: int, max_events: int, *,
        progress: Optional[Callable[[int, int], object]] = None,
    ) -> Outcome: ...
    def set_restitution(self, restitution: Restitution, tc: float = 0.0) -> None: ...
    @property
    def restitution(self) -> Restitution: ...
    @property
    def tc(self) -> float: ...
    @property
    def n(self) -> int: ...
    @property
    def box(self) -> Tuple[float, float]: ...
    @property
    def is_polydisperse(self) -> bool: ...
    @property
    def precision(self) -> Precision: ...
    @property
    def time(self) -> float: ...
    @property
    def collisions(self) -> int: ...
    @property
    def collision_virial(self) -> float: ...
    @property
    def counters(self) -> Counters: ...
    @property
    def positions(self) -> FloatArray: ...
    @property
    def velocities(self) -> FloatArray: ...
    @property
    def diameters(self) -> FloatArray: ...
    @property
    def masses(self) -> FloatArray: ...
    @property
    def kinetic_energy(self) -> float: ...
    @property
    def initial_energy(self) -> float: ...
    @property
    def momentum(self) -> Tuple[float, float]: ...
    @property
    def heap_bytes(self) -> int: ...
    @property
    def cells(self) -> Tuple[int, int]: ...
    @property
    def state_hash(self) -> int: ...
    @property
    def checkpoint_size(self) -> int: ...
    def checkpoint(self) -> bytes: ...
    @staticmethod
    def restore(data: bytes) -> Simulation: ...
    def __copy__(self) -> Simulation: ...
    def __deepcopy__(self, memo: object) -> Simulation: ...
