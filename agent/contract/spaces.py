"""The observation space every environment of ours declares: the flat 525-tile grid."""

import numpy as np
from gymnasium import spaces

from agent.contract.config import DrivingConfig


def observation_space(cfg: DrivingConfig) -> spaces.Box:
    g = cfg.grid
    return spaces.Box(g.off_road_value, g.max_value, shape=(g.size,), dtype=np.float32)
