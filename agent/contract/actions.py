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


#: The lighter steps of the emergency brake (m/s^2, whole numbers between the comfort brake's 2
#: and the emergency brake's 9), indices 8 to 13. The supervisor takes one, also only when no
#: high-level action is safe and only where followers never brake (our simulator), where it
#: ranks with the best of the brakes: braking harder than the worst case needs sheds speed that
#: a car behind may then run into (a car entering the road behind the ego, docs/shield.md).
#: Continuations of the search and the plan use the full brake only.
LIGHTER_BRAKES_MPS2 = (3.0, 4.0, 5.0, 6.0, 7.0, 8.0)
#: Every brake's deceleration, indexed by action - EMERGENCY_BRAKE: the full brake first.
BRAKE_DECELS_MPS2 = np.array([EMERGENCY_DECEL_MPS2, *LIGHTER_BRAKES_MPS2])
#: The brakes' action indices: the emergency brake, then its lighter steps, lightest first.
BRAKES = tuple(range(EMERGENCY_BRAKE, EMERGENCY_BRAKE + len(BRAKE_DECELS_MPS2)))


def is_brake(actions: np.ndarray) -> np.ndarray:
    """Which of ``actions`` are the supervisor's brakes (the emergency brake or a lighter step),
    beyond the paper's 7: they keep the lane and always act."""
    return np.asarray(actions, dtype=np.int64) >= EMERGENCY_BRAKE


def step_acceleration(actions: np.ndarray, speed_mps: np.ndarray, step_s: float) -> np.ndarray:
    """The acceleration (N,) each applied action holds for the step, a brake's limited so that
    the ego stops at 0 rather than reversing."""
    actions = np.asarray(actions, dtype=np.int64)
    brake = is_brake(actions)
    a = ACCELERATION_MPS2[np.where(brake, int(Action.KEEP), actions)]
    decel = BRAKE_DECELS_MPS2[np.where(brake, actions - EMERGENCY_BRAKE, 0)]
    stop = -np.minimum(decel, np.asarray(speed_mps, dtype=np.float64) / step_s)
    return np.where(brake, stop, a)


def step_lane_delta(actions: np.ndarray) -> np.ndarray:
    """The lane change (N,) of each applied action (a brake keeps the lane)."""
    actions = np.asarray(actions, dtype=np.int64)
    return LANE_DELTA[np.where(is_brake(actions), int(Action.KEEP), actions)]


#: The names of the actions a supervised policy may take: the 7, the emergency brake, then its
#: lighter steps (``brake_3`` brakes at 3 m/s^2).
SUPERVISOR_ACTION_NAMES: tuple[str, ...] = (
    *ACTION_NAMES,
    "emergency_brake",
    *(f"brake_{int(d)}" for d in LIGHTER_BRAKES_MPS2),
)
