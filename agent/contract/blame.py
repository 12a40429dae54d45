"""Who is to blame for a collision: responsibility-sensitive safety, judged on the true scene.

A collision is the ego's fault when it hits a vehicle it could have stopped for, had it kept
a safe distance from the moment that vehicle was in its lane, or when it changed into an unsafe
gap. It is not the ego's fault when it is rear-ended in the lane it kept, when it is cut in on
at an unsafe gap, or when a vehicle appears (an insertion, the end of an occlusion) inside the
distance it needs to stop. This is RSS's rule (Shalev-Shwartz, Shammah and Shashua, "On a Formal
Model of Safe and Scalable Self-driving Cars", arXiv:1708.06374, 2017: a safe longitudinal
distance, and blame on the car that cut in) and "legal safety" (Pek, Manzinger, Koschi and
Althoff, "Using online verification to prevent autonomous vehicles from causing accidents",
Nature Machine Intelligence 2, 518-528, 2020: the ego must never cause a collision, and is not
blamed where others break the traffic rules).

Every collision gets one :class:`CollisionClass`, the first that matches, in this order: the
ego between lanes, the other between lanes (a cut-in), the other appeared, the ego rear-ended,
the ego hit something ahead. Our simulator and SUMO's bridge call :func:`classify`; the tables
keep both counts (collisions, and those at fault).
"""

from dataclasses import dataclass
from enum import StrEnum

import numba

from agent.jitcache import tie_to_imports


@dataclass(frozen=True)
class RssParams:
    """RSS's parameters, fixed before any run: intel/ad-rss-lib's initial values (its
    doc/ad_rss/Appendix-ParameterDiscussion.md; the brakes are "a rule of thumb ... in German
    driving schools")."""

    #: rho_ego: the ego's response time (s).
    ego_response_s: float = 1.0
    #: rho_other: every other vehicle's response time (s), assumed human.
    other_response_s: float = 2.0
    #: alpha_accel,max: how hard a follower may accelerate during its response time (m/s^2).
    max_accel_mps2: float = 3.5
    #: alpha_brake,min: how hard a follower is sure to brake after its response time (m/s^2).
    min_brake_mps2: float = 4.0
    #: alpha_brake,max: how hard a leader may brake (m/s^2).
    max_brake_mps2: float = 8.0


RSS = RssParams()


@numba.njit(cache=True)
def safe_distance(v_rear, v_front, response_s, accel, min_brake, max_brake):
    """RSS's safe longitudinal gap (m) for a follower at ``v_rear`` behind a leader at
    ``v_front``: the follower accelerates for its response time, then brakes at ``min_brake``;
    the leader brakes at ``max_brake`` from the start. Compiled: the search calls it too."""
    v_resp = v_rear + response_s * accel
    d = (
        v_rear * response_s
        + 0.5 * accel * response_s * response_s
        + v_resp * v_resp / (2.0 * min_brake)
        - v_front * v_front / (2.0 * max_brake)
    )
    return max(d, 0.0)


def rss_gap(v_rear: float, v_front: float, rear_is_ego: bool, p: RssParams = RSS) -> float:
    """:func:`safe_distance` with the follower's response time: the ego's or another's."""
    response = p.ego_response_s if rear_is_ego else p.other_response_s
    return float(
        safe_distance(
            v_rear, v_front, response, p.max_accel_mps2, p.min_brake_mps2, p.max_brake_mps2
        )
    )


class CollisionClass(StrEnum):
    """What a collision was, the first of these that matches."""

    #: The ego was changing lanes, or had come into the other's lane within that one's
    #: response time (RSS's cut-in): at fault if it changed into an unsafe gap.
    EGO_CHANGING = "ego_changing"
    #: The other was changing into the ego's lane: at fault only if the gap was safe when it
    #: came in and the ego then ran into it from behind.
    CUT_IN = "cut_in"
    #: The other was not there a decision ago (inserted, or out of sight): never at fault.
    APPEARED = "appeared"
    #: The other came from behind in the lane the ego kept: never at fault.
    REAR_ENDED = "rear_ended"
    #: The ego ran into a vehicle ahead in its lane: at fault.
    AHEAD = "ahead"


@dataclass(frozen=True)
class CollisionScene:
    """A collision's partner as it was at the start of the second it happened in (the last
    decision; with ``ego_changing``, the decision its lane change began at), in the ego's
    route coordinates.

    :param gap_m: the bumper-to-bumper gap along the road then (negative: overlapping); with
        ``ego_changing``, when the ego's change began.
    :param other_ahead: its front was ahead of the ego's (then).
    :param ego_speed_mps, other_speed_mps: both speeds then.
    :param ego_changing: the ego was between lanes when they hit, or had come into the
        other's lane less than the other's response time (``RssParams.other_response_s``) ago.
    :param other_in_new_lane: with ``ego_changing``: the other was in the lane the ego changed
        into (else in the lane it was leaving).
    :param other_changing: the other was changing lanes (SUMO: its lane changed this second, or
        it was between lanes); never in our simulator, whose traffic keeps its lane.
    :param appeared: the other was not sensed at the last decision (inserted since, or hidden).
    """

    gap_m: float
    other_ahead: bool
    ego_speed_mps: float
    other_speed_mps: float
    ego_changing: bool = False
    other_changing: bool = False
    appeared: bool = False
    other_in_new_lane: bool = True


@dataclass(frozen=True)
class Blame:
    """One collision's class, whether the ego caused it, and who entered whose lane."""

    kind: CollisionClass
    at_fault: bool
    #: "ego" (the ego entered the other's lane), "other" (the other entered the ego's), or "".
    entered: str = ""

    def as_dict(self) -> dict[str, object]:
        return {"class": self.kind.value, "at_fault": self.at_fault, "entered": self.entered}


def _unsafe(scene: CollisionScene, p: RssParams) -> bool:
    """The gap at the second's start was below RSS's safe distance for whichever followed."""
    if scene.other_ahead:
        need = rss_gap(scene.ego_speed_mps, scene.other_speed_mps, True, p)
    else:
        need = rss_gap(scene.other_speed_mps, scene.ego_speed_mps, False, p)
    return scene.gap_m < need


def classify(scene: CollisionScene, p: RssParams = RSS) -> Blame:
    """The collision's class (the first that matches) and the ego's blame, by RSS."""
    if scene.ego_changing:
        # Into an unsafe gap: the ego's fault. In the lane it was leaving, the car behind was
        # following it there (not the ego's fault); one ahead there it ran into (its fault).
        if scene.other_in_new_lane:
            return Blame(CollisionClass.EGO_CHANGING, _unsafe(scene, p), "ego")
        return Blame(CollisionClass.EGO_CHANGING, scene.other_ahead, "")
    if scene.other_changing:
        # Cut in on at an unsafe gap: not the ego's fault. At a safe gap, a leader that came
        # in is the ego's to stay clear of; a car that cut in behind and hit it is never.
        fault = scene.other_ahead and not _unsafe(scene, p)
        return Blame(CollisionClass.CUT_IN, fault, "other")
    if scene.appeared:
        return Blame(CollisionClass.APPEARED, False)
    if not scene.other_ahead:
        return Blame(CollisionClass.REAR_ENDED, False)
    return Blame(CollisionClass.AHEAD, True)


tie_to_imports(__name__)  # renew the cached code when what it imports changes
