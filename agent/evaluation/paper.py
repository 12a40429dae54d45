"""The paper's published figures, to print beside ours (BRIEF section 1)."""

from agent.contract.policies import PolicyName

#: Table 1, per entry interval (s) and policy: (collisions, lane changes, desired speed %),
#: totals over 100 scenarios.
TABLE1: dict[float, dict[str, tuple[int, int, int]]] = {
    8.0: {PolicyName.DP: (0, 84, 85), PolicyName.RL: (0, 81, 73)},
    4.0: {PolicyName.DP: (0, 127, 83), PolicyName.RL: (0, 115, 64)},
    2.0: {PolicyName.DP: (0, 120, 87), PolicyName.RL: (0, 108, 62)},
    1.0: {PolicyName.DP: (0, 70, 72), PolicyName.RL: (2, 62, 56)},
}

#: Table 2: RL collisions over 100 scenarios, per entry interval (s) and position error fraction.
TABLE2: dict[float, dict[float, int]] = {
    8.0: {0.05: 0, 0.10: 0, 0.15: 0},
    4.0: {0.05: 0, 0.10: 0, 0.15: 0},
    2.0: {0.05: 0, 0.10: 1, 0.15: 1},
    1.0: {0.05: 3, 0.10: 4, 0.15: 4},
}

#: Table 3, per slow-vehicle speed (m/s), sigma and policy:
#: (collision rate %, lane changes per scenario, average speed m/s).
TABLE3: dict[float, dict[float, dict[str, tuple[float, float, float]]]] = {
    18.0: {
        0.0: {
            PolicyName.RL: (2, 1.93, 20.71),
            PolicyName.SUMO_DEFAULT: (0, 0.99, 20.22),
            PolicyName.SUMO_MANUAL: (0, 0.0, 19.48),
        },
        0.5: {
            PolicyName.RL: (3, 1.92, 20.09),
            PolicyName.SUMO_DEFAULT: (0, 0.89, 19.57),
            PolicyName.SUMO_MANUAL: (0, 0.0, 19.05),
        },
    },
    16.0: {
        0.0: {
            PolicyName.RL: (2, 2.02, 20.04),
            PolicyName.SUMO_DEFAULT: (0, 0.33, 18.41),
            PolicyName.SUMO_MANUAL: (0, 0.0, 17.47),
        },
        0.5: {
            PolicyName.RL: (4, 1.83, 19.87),
            PolicyName.SUMO_DEFAULT: (0, 0.31, 17.67),
            PolicyName.SUMO_MANUAL: (0, 0.0, 17.26),
        },
    },
}
