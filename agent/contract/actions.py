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
