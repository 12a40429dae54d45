"""Typed configuration of the contract: the paper's numbers and every choice it leaves open.

The README's "Decisions" section explains each default; change them here, nowhere else.
"""

from dataclasses import dataclass, field


@dataclass(frozen=True)
class RewardWeights:
    """Weights w1..w5 of eq. (5) of the paper."""

    danger: float = 1.0
    speed: float = 0.5
    collision: float = 20.0
    acceleration: float = 0.01
    lane_change: float = 0.01

    def as_list(self) -> list[float]:
        return [self.danger, self.speed, self.collision, self.acceleration, self.lane_change]


@dataclass(frozen=True)
class GridSpec:
    """The sensed area as a 3 x 175 matrix of 1 m tiles; row 0 is the lane to the ego's left."""

    behind_m: int = 75
    ahead_m: int = 100
    tile_m: float = 1.0
    rows: int = 3
    free_value: float = 0.0
    off_road_value: float = -1.0
    #: Largest speed a tile may carry (m/s); the service rejects grids outside [-1, max].
    max_value: float = 60.0
    #: What a vehicle slower than this paints (m/s): a stopped car is not free road. The paper
    #: paints speed, so a car at a standstill would read 0, free road, to the policy and to its
    #: supervisor alike; this one deviation makes a queue visible (docs/decisions.md).
    stopped_value: float = 0.01

    @property
    def tiles(self) -> int:
        return int(round((self.behind_m + self.ahead_m) / self.tile_m))

    @property
    def shape(self) -> tuple[int, int]:
        return (self.rows, self.tiles)

    @property
    def size(self) -> int:
        return self.rows * self.tiles

    def as_dict(self) -> dict:
        return {
            "rows": self.rows,
            "tiles": self.tiles,
            "behind_m": self.behind_m,
            "ahead_m": self.ahead_m,
            "tile_m": self.tile_m,
            "free_value": self.free_value,
            "off_road_value": self.off_road_value,
            "max_value": self.max_value,
            "stopped_value": self.stopped_value,
        }


#: The contract fields every trajectory file's header repeats.
TRAJECTORY_FIELDS = (
    "vehicle_length_m",
    "delta0_m",
    "delta",
    "step_s",
    "desired_speed_mps",
    "weights",
)


@dataclass(frozen=True)
class DrivingConfig:
    """How the ego moves and how the reward measures it (BRIEF section 2)."""

    #: Every vehicle is this long (m); SUMO's default passenger car is 5 m too.
    vehicle_length_m: float = 5.0
    #: delta is the bumper-to-bumper gap along the lane, not the centre distance.
    delta: str = "gap"
    #: Minimum safe gap (m): f(delta) = exp(-(delta - delta0)) reaches 1, a collision, here.
    delta0_m: float = 2.0
    desired_speed_mps: float = 21.0
    #: The ego's speed stays in [0, max_speed_mps]; an action that would leave it acts as keep.
    #: Capped at the desired speed: going faster only costs reward.
    max_speed_mps: float = 21.0
    #: A step counts as "at desired speed" when |v - v_d| <= this. The ego enters at a whole m/s
    #: and changes speed by whole m/s, so its speed is exactly v_d or at least 1 m/s off.
    desired_speed_tolerance_mps: float = 1e-6
    step_s: float = 1.0
    horizon_steps: int = 60
    weights: RewardWeights = field(default_factory=RewardWeights)
    grid: GridSpec = field(default_factory=GridSpec)

    def trajectory_fields(self) -> dict:
        """What every trajectory file's header states about the contract (BRIEF section 3)."""
        full = self.as_dict()
        return {key: full[key] for key in TRAJECTORY_FIELDS}

    def as_dict(self) -> dict:
        return {
            "vehicle_length_m": self.vehicle_length_m,
            "delta": self.delta,
            "delta0_m": self.delta0_m,
            "desired_speed_mps": self.desired_speed_mps,
            "max_speed_mps": self.max_speed_mps,
            "desired_speed_tolerance_mps": self.desired_speed_tolerance_mps,
            "step_s": self.step_s,
            "horizon_steps": self.horizon_steps,
            "weights": self.weights.as_list(),
            "grid": self.grid.as_dict(),
        }
