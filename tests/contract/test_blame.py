"""Whose fault a collision is: RSS's safe distance worked by hand, and each class of
:func:`classify` with the gap on either side of it."""

import pytest

from agent.contract.blame import (
    RSS,
    Blame,
    CollisionClass,
    CollisionScene,
    RssParams,
    classify,
    rss_gap,
    safe_distance,
)

#: RSS's gap for the ego following at 20 m/s a leader at 20 m/s, by hand (rho 1 s, 3.5 m/s^2
#: for the response, 4 m/s^2 sure brake, the leader's 8 m/s^2):
#: 20 + 3.5 / 2 + 23.5^2 / 8 - 20^2 / 16 = 20 + 1.75 + 69.03125 - 25.
EGO_BEHIND_20_20 = 65.78125


def test_safe_distance_by_hand():
    assert rss_gap(20.0, 20.0, rear_is_ego=True) == pytest.approx(EGO_BEHIND_20_20)
    # another driver follows: rho 2 s. 40 + 7 + 27^2 / 8 - 25 = 113.125
    assert rss_gap(20.0, 20.0, rear_is_ego=False) == pytest.approx(113.125)
    # behind a stopped car at 10 m/s: 10 + 1.75 + 13.5^2 / 8 = 34.53125
    assert rss_gap(10.0, 0.0, rear_is_ego=True) == pytest.approx(34.53125)


def test_safe_distance_is_never_negative_and_grows_with_the_followers_speed():
    # standing behind a leader at 30 m/s: 1.75 + 3.5^2 / 8 - 56.25 < 0, so 0
    assert rss_gap(0.0, 30.0, True) == 0.0
    rears = [rss_gap(v, 15.0, True) for v in range(0, 35, 5)]
    fronts = [rss_gap(20.0, v, True) for v in range(0, 35, 5)]
    assert rears == sorted(rears) and rears[-1] > rears[0]
    assert fronts == sorted(fronts, reverse=True) and fronts[0] > fronts[-1]


def test_harder_sure_braking_shortens_the_gap():
    soft = rss_gap(20.0, 20.0, True, RssParams(min_brake_mps2=4.0))
    hard = rss_gap(20.0, 20.0, True, RssParams(min_brake_mps2=8.0))
    assert hard == pytest.approx(soft - 23.5**2 / 8 + 23.5**2 / 16)
    raw = safe_distance(20.0, 20.0, 1.0, 3.5, 4.0, 8.0)
    assert raw == pytest.approx(EGO_BEHIND_20_20)


def scene(gap: float, ahead: bool = True, **kw) -> CollisionScene:
    return CollisionScene(gap, ahead, 20.0, 20.0, **kw)


SAFE, UNSAFE = EGO_BEHIND_20_20 + 1.0, EGO_BEHIND_20_20 - 1.0


@pytest.mark.parametrize(
    "case, kind, at_fault, entered",
    [
        (scene(1.0), "ahead", True, ""),
        (scene(1.0, ahead=False), "rear_ended", False, ""),
        (scene(1.0, appeared=True), "appeared", False, ""),
        # changing into the other's lane: the ego's fault below RSS's gap, not above
        (scene(UNSAFE, ego_changing=True), "ego_changing", True, "ego"),
        (scene(SAFE, ego_changing=True), "ego_changing", False, "ego"),
        # the car behind came into the ego's new lane gap: its gap is another's (rho 2 s)
        (scene(112.0, ahead=False, ego_changing=True), "ego_changing", True, "ego"),
        (scene(114.0, ahead=False, ego_changing=True), "ego_changing", False, "ego"),
        # in the lane it was leaving: one ahead it ran into, one behind followed it
        (scene(1.0, ego_changing=True, other_in_new_lane=False), "ego_changing", True, ""),
        (scene(1.0, False, ego_changing=True, other_in_new_lane=False), "ego_changing", False, ""),
        # cut in on: at an unsafe gap not the ego's fault; at a safe one, a leader is its to
        # stay clear of; one cutting in behind never is
        (scene(UNSAFE, other_changing=True), "cut_in", False, "other"),
        (scene(SAFE, other_changing=True), "cut_in", True, "other"),
        (scene(200.0, ahead=False, other_changing=True), "cut_in", False, "other"),
    ],
)
def test_each_class_and_its_blame(case, kind, at_fault, entered):
    assert classify(case) == Blame(CollisionClass(kind), at_fault, entered)


def test_the_first_class_that_matches_wins():
    """Both changing: the ego's change is judged; the other changing and appeared: a cut-in."""
    both = scene(UNSAFE, ego_changing=True, other_changing=True, appeared=True)
    assert classify(both).kind is CollisionClass.EGO_CHANGING
    other = scene(UNSAFE, other_changing=True, appeared=True)
    assert classify(other).kind is CollisionClass.CUT_IN


def test_blame_as_a_record_carries_it():
    blame = classify(scene(1.0))
    assert blame.as_dict() == {"class": "ahead", "at_fault": True, "entered": ""}
    assert RSS == RssParams()
