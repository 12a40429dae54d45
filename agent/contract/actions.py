"""The seven high-level actions of the paper, named once."""

from enum import IntEnum

import numpy as np


class Action(IntEnum):
    """One decision per second. Lanes are numbered as SUMO numbers them (0 = rightmost)."""

    LANE_LEFT = 0
    LANE_RIGHT = 1
    ACCELERATE_1 = 2
    ACCELERATE_2 = 3
    DECELERATE_1 = 4
    DECELERATE_2 = 5
    KEEP = 6

    @property
    def label(self) -> str:
        return ACTION_NAMES[self.value]

    @classmethod
    def from_label(cls, label: str) -> "Action":
        try:
            return cls(ACTION_NAMES.index(label))
        except ValueError:
            raise ValueError(f"unknown action {label!r}; expected one of {ACTION_NAMES}") from None


ACTION_NAMES: tuple[str, ...] = (
    "lane_left",
    "lane_right",
    "accelerate_1",
    "accelerate_2",
    "decelerate_1",
    "decelerate_2",
    "keep",
)

#: Longitudinal acceleration (m/s^2) held for the whole step, indexed by action.
ACCELERATION_MPS2 = np.array([0.0, 0.0, 1.0, 2.0, -1.0, -2.0, 0.0])
#: Lane index change, indexed by action: left is +1 because SUMO counts lanes from the right.
LANE_DELTA = np.array([1, -1, 0, 0, 0, 0, 0])
#: The hardest brake of the 7 (m/s^2, positive).
MAX_BRAKE_MPS2 = float(-ACCELERATION_MPS2.min())

#: The supervisor's emergency brake (``rl-shield``), beyond the paper's 7: index 7, taken only
#: when no high-level action is safe. Both simulators carry it out; the network never outputs it.
EMERGENCY_BRAKE = len(ACTION_NAMES)
#: Its deceleration (m/s^2), held for the whole step (less if the ego stops first): a car's
#: emergency brake, not a comfort brake. 9 m/s^2 is SUMO's ``emergencyDecel`` of its default
#: passenger car (vClass passenger; sumo.dlr.de/docs/Vehicle_Type_Parameter_Defaults.html),
#: the ego's type and every manual driver's, and about what a passenger car's brakes give on dry
#: asphalt (ad-rss-lib names modern cars' 12 m/s^2 as the physical upper end). A whole number
#: keeps the ego's speeds on whole m/s in our simulator.
EMERGENCY_DECEL_MPS2 = 9.0


def step_acceleration(actions: np.ndarray, speed_mps: np.ndarray, step_s: float) -> np.ndarray:
    """The acceleration (N,) each applied action holds for the step, the emergency brake's
    limited so that the ego stops at 0 rather than reversing."""
    actions = np.asarray(actions, dtype=np.int64)
    emergency = actions == EMERGENCY_BRAKE
    a = ACCELERATION_MPS2[np.where(emergency, int(Action.KEEP), actions)]
    stop = -np.minimum(EMERGENCY_DECEL_MPS2, np.asarray(speed_mps, dtype=np.float64) / step_s)
    return np.where(emergency, stop, a)


def step_lane_delta(actions: np.ndarray) -> np.ndarray:
    """The lane change (N,) of each applied action (the emergency brake keeps the lane)."""
    actions = np.asarray(actions, dtype=np.int64)
    return LANE_DELTA[np.where(actions == EMERGENCY_BRAKE, int(Action.KEEP), actions)]


#: The names of the actions a supervised policy may take: the 7, then the emergency brake.
SUPERVISOR_ACTION_NAMES: tuple[str, ...] = (*ACTION_NAMES, "emergency_brake")
