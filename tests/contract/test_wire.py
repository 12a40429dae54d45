"""The wire format, written once: what the client writes of a road, the service reads back as
the same road; a value out of its range is refused, naming it. (Through the real service:
``tests/policy/test_remote.py``.)"""

import math

import numpy as np
import pytest

from agent.contract.road import NUMBERS, RoadContext
from agent.contract.wire import (
    MAX_SCENE_VEHICLES,
    WIRE,
    WireError,
    from_wire,
    scene_from_wire,
    scene_to_wire,
    to_wire,
)

MASK = np.ones((3, 7), dtype=bool)
MASK[1, 5] = False  # no lane change left on scene 1
ROAD = RoadContext(
    speed_limit_mps=np.array([np.inf, 13.9, 1 / 3]),
    others_decel_mps2=np.array([np.nan, 4.5, 7.25]),
    position_error=np.array([0.0, 0.05, 0.1]),
    action_mask=MASK,
    leaders_decel_mps2=np.array([np.nan, 9.0, 0.1]),
    others_accel_mps2=np.array([np.nan, 2.6, 0.0]),
    recent_lane_change=np.array([0.0, -1.0, 1.0]),
    lane_change_age_s=np.array([np.inf, 3.0, 120.0]),
)


def _same(a: float, b: float) -> bool:
    return a == b or (math.isnan(a) and math.isnan(b))


@pytest.mark.parametrize("i", range(3))
def test_what_the_client_writes_the_service_reads_back(i):
    query = to_wire(ROAD, i)
    assert all(isinstance(v, str) for v in query.values())  # query text, as HTTP carries it
    back = from_wire(query, 2, "query")
    for name in NUMBERS:
        assert all(_same(float(getattr(ROAD, name)[i]), float(v)) for v in getattr(back, name))
    np.testing.assert_array_equal(back.action_mask, np.tile(MASK[i], (2, 1)))


def test_an_open_road_sends_only_the_routes_lanes():
    """A default is never sent, so a request stays short and means what it did before."""
    assert to_wire(RoadContext.open_road(1), 0) == {}
    assert set(to_wire(ROAD, 0)) == {"feasible"}
    assert to_wire(ROAD, 1)["recent_lane_change"] == "-1"  # a whole number, as documented


def test_v2_parameters_are_read_as_json():
    road = from_wire({"speed_limit_mps": 13.9, "feasible": [True] * 7}, 1, "parameters")
    assert road.speed_limit_mps[0] == 13.9 and road.action_mask.all()


@pytest.mark.parametrize(
    ("values", "message"),
    [
        ({"speed_limit_mps": "0"}, "query speed_limit_mps is '0'; it must be a number above 0"),
        ({"others_decel_mps2": "nan"}, "others_decel_mps2 is 'nan'; it must be a number above 0"),
        (
            {"position_error": "1"},
            "position_error is '1'; it must be a number at least 0 and below 1",
        ),
        ({"others_accel_mps2": "-2"}, "others_accel_mps2 is '-2'; it must be a number at least 0"),
        ({"recent_lane_change": "0.5"}, "recent_lane_change is '0.5'; it must be -1, 0 or 1"),
        ({"lane_change_age_s": "soon"}, "lane_change_age_s is 'soon'; it must be a number"),
        ({"speed_limit_mps": True}, "speed_limit_mps is true; it must be a number"),
        ({"feasible": "111111"}, "feasible is '111111'; it must be 7 flags"),
        ({"feasible": "1111110"}, "feasible must allow keep"),
    ],
)
def test_a_value_out_of_range_is_refused_naming_it(values, message):
    with pytest.raises(WireError, match=message.replace("(", r"\(")):
        from_wire(values, 1, "query")


def test_every_number_of_the_context_is_on_the_wire():
    assert set(WIRE) == set(NUMBERS)


@pytest.mark.parametrize("tracked", [False, True])
def test_a_scene_the_client_writes_the_service_reads_back_exactly(tracked):
    """Our simulator's list sensor, noise on, through the wire: every sensed vehicle's lane and
    float64 front, speed and length come back bit for bit, for each grid of a request, and
    the bounds of its front where a tracker gave them."""
    from agent.policy.tracking import SceneTracker
    from agent.sim.env import FreewayVectorEnv

    env = FreewayVectorEnv(num_envs=3, entry_interval_s=1.0, noise=0.1)
    env.reset(seed=2)
    tracker = SceneTracker(1.0)
    for _ in range(5):
        if tracked:
            tracker.narrow(env.scene(), np.full(3, 0.1), np.ones(3, dtype=bool))
        env.step(np.full(3, 6))
    scene = env.scene()
    names = ["lane", "front_m", "speed_mps", "length_m"]
    if tracked:
        scene = tracker.narrow(scene, np.full(3, 0.1), np.ones(3, dtype=bool))
        names += ["front_lo_m", "front_hi_m"]
    for i in range(3):
        text = scene_to_wire(scene, i)
        back = scene_from_wire(text, 1, "query")
        known = scene.sensed[i]
        assert known.sum() > 3 and back.sensed.shape == (1, known.sum())
        assert (back.front_lo_m is not None) == tracked
        for name in names:
            for row in getattr(back, name):
                assert np.array_equal(row, getattr(scene, name)[i][known])
        for name in ("ego_lane", "ego_speed_mps", "n_lanes", "steps_left"):
            assert (getattr(back, name) == getattr(scene, name)[i]).all()


_SCENE = {"ego_lane": 0, "ego_speed_mps": 12.5, "n_lanes": 2, "steps_left": 9, "vehicles": []}


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ("{", "query scene is '{'; it must be a JSON object"),
        ({"ego_lane": 0}, "must have exactly"),
        ({**_SCENE, "extra": 1}, "extra ['extra']"),
        ({**_SCENE, "ego_lane": 2}, "query scene.ego_lane is 2; it must be a whole number 0 to 1"),
        ({**_SCENE, "ego_speed_mps": -1}, "ego_speed_mps is -1; it must be a number at least 0"),
        ({**_SCENE, "ego_speed_mps": 21.5}, "at least 0 and at most 21"),  # the contract's top
        ({**_SCENE, "steps_left": 61}, "steps_left is 61; it must be a whole number 1 to 60"),
        ({**_SCENE, "n_lanes": 9}, "n_lanes is 9; it must be a whole number 1 to 8"),
        ({**_SCENE, "vehicles": [[1, 10**400, 2.0, 4.0]]}, "front_m is 1000000"),  # no overflow
        ({**_SCENE, "vehicles": [[1, 3.0, 61.0, 4.0]]}, "speed_mps is 61.0"),
        ({**_SCENE, "steps_left": 1.5}, "steps_left is 1.5"),
        ({**_SCENE, "vehicles": [[0, 1.0, 2.0]]}, "vehicles[0] is [0, 1.0, 2.0]; it must be"),
        ({**_SCENE, "vehicles": [[1, "x", 2.0, 4.0]]}, "vehicles[0] front_m is 'x'; it must be"),
        (
            {**_SCENE, "vehicles": [[1, 3.0, 2.0, 0.0]]},
            "length_m is 0.0; it must be a number above 0",
        ),
        ({**_SCENE, "vehicles": [[0, 1.0, 2.0, 4.0]] * (MAX_SCENE_VEHICLES + 1)}, "at most"),
        (
            {**_SCENE, "vehicles": [[0, 9.0, 2.0, 4.0, 8.5, 9.5], [1, 1.0, 2.0, 4.0]]},
            "vehicles[1] is [1, 1.0, 2.0, 4.0]; it must be [lane, front_m, speed_mps, length_m, "
            "front_lo_m, front_hi_m] as the first vehicle is",
        ),
        (
            {**_SCENE, "vehicles": [[0, 9.0, 2.0, 4.0, 9.5, 8.5]]},
            "vehicles[0] has front_lo_m 9.5 above front_hi_m 8.5",
        ),
        ({**_SCENE, "vehicles": [[0, 9.0, 2.0, 4.0, 8.5, "9"]]}, "front_hi_m is '9'"),
        (
            {**_SCENE, "vehicles": [[0, 9.0, 2.0, 4.0, 8.5, 10.0**7]]},
            "front_hi_m is 10000000.0; it must be a number at least -1e+06 and at most 1e+06",
        ),
    ],
)
def test_a_scene_that_is_not_one_is_refused_naming_what_is_wrong(change, message):
    with pytest.raises(WireError) as caught:
        scene_from_wire(change, 1, "query")
    assert message in str(caught.value)


def test_a_tracked_scene_the_client_builds_near_the_window_is_read_at_any_error_bound():
    """A front shown near the fronts' bound under a large error bound has bounds beyond it
    (shown / (1 - 0.9)): the service reads what its client sends."""
    from agent.contract.sensing import SensedScene
    from agent.policy.tracking import SceneTracker

    scene = SensedScene(
        ego_lane=np.array([0]),
        ego_speed_mps=np.array([12.5]),
        n_lanes=np.array([2]),
        steps_left=np.array([9]),
        lane=np.array([[1]]),
        front_m=np.array([[104.0]]),
        speed_mps=np.array([[10.0]]),
        length_m=np.array([[5.0]]),
        sensed=np.ones((1, 1), dtype=bool),
    )
    tracked = SceneTracker(1.0).narrow(scene, np.array([0.9]), np.ones(1, dtype=bool))
    back = scene_from_wire(scene_to_wire(tracked, 0), 1, "query")
    assert back.front_hi_m[0, 0] == tracked.front_hi_m[0, 0] == pytest.approx(1040.0)


def test_a_scene_describes_one_grid():
    with pytest.raises(WireError, match="query scene describes one grid; the request has 2"):
        scene_from_wire(_SCENE, 2, "query")
