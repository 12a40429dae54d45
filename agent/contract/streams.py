"""Scenario streams: every scenario comes from (purpose, seed, episode).

Training, checkpoint selection and the tables draw from different streams, so they never share
a scenario whatever seeds a user picks: the purpose is part of the entropy of the episode's
``numpy.random.SeedSequence``, so the same (seed, episode) of two purposes are independent
draws. The envs default to the train stream (an RL library trains on them); the trainer's
validation uses validate, and every evaluating command evaluate.
"""

from enum import StrEnum

import numpy as np


class Stream(StrEnum):
    """What a scenario is for."""

    TRAIN = "train"
    VALIDATE = "validate"
    EVALUATE = "evaluate"


def seed_sequence(
    stream: Stream | str, seed: int, episode: int, *part: int
) -> np.random.SeedSequence:
    """The seed of episode ``episode`` of ``seed`` in ``stream``; ``part`` tells apart the
    independent draws of one episode (its traffic, its sensor noise, SUMO's seed)."""
    purpose = int.from_bytes(Stream(stream).value.encode(), "big")
    return np.random.SeedSequence([purpose, int(seed), int(episode), *part])
