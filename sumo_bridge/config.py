"""Typed configuration of the ego and of a trial. Units are in the field names.

A bad value fails when the config is built, naming the field (:class:`ConfigError`).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, replace

from .errors import ConfigError

AGENT_MODES = ("follow", "paper", "right-of-way")
"""``follow``: agents ignore the ego at the junction only; ``paper``: everywhere;
``right-of-way``: agents treat the ego as any vehicle (they yield to it where it has
priority), except the share ``TrialConfig.violators`` who ignore it at the junction."""


def check_agent_mode(mode: str) -> str:
    """``mode`` if it is one of :data:`AGENT_MODES`; a one-line error naming them otherwise."""
    if mode not in AGENT_MODES:
        raise ConfigError(f"unknown --agent-mode {mode!r}; known: {', '.join(AGENT_MODES)}")
    return mode


@dataclass(frozen=True)
class Tier:
    """A benchmark traffic tier: how agents treat the ego, the share of violators and the
    flows per density (``--tier``; every value is recorded in a run's run.json)."""

    name: str
    agent_mode: str
    violators: float = 0.0
    flow_vph: tuple = ()
    """((density, vehicles per hour and arm), ...); a density not named has no flow."""
    ego_approach: str | None = None
    """The benchmark's ``--ego-approach`` unless one is given (None: the arm nearest south)."""
    pedestrians_ph: tuple = ()
    """((density, pedestrians per hour and crossing), ...); only junctions with crossings have any."""
    timeout_s: float = 40.0
    """``TrialConfig.timeout_s`` of the tier's trials."""
    about: str = ""
    contest: bool = False
    """``TrialConfig.contest``: one car in every trial timed to meet the ego."""

    def flow_for(self, density: str) -> float:
        return dict(self.flow_vph).get(density, 0.0)

    def pedestrians_for(self, density: str) -> float:
        return dict(self.pedestrians_ph).get(density, 0.0)

    def trial_config(self, density: str) -> "TrialConfig":
        """The :class:`TrialConfig` of this tier's trials at ``density`` (what the benchmark plays)."""
        return TrialConfig(agent_mode=self.agent_mode, violators=self.violators, flow_vph=self.flow_for(density),
                           pedestrians_ph=self.pedestrians_for(density), timeout_s=self.timeout_s,
                           contest=self.contest)


_REACTIVE = Tier("reactive", "right-of-way", 0.3, (("easy", 100.0), ("middle", 150.0), ("hard", 200.0)), "all",
                 (("easy", 40.0), ("middle", 60.0), ("hard", 80.0)), 60.0,
                 about="the nine scenes with the junction's right of way played between agents and the ego, "
                       "three in ten agents violating it, flows on every arm, pedestrians at zebra crossings (where a "
                       "junction has them), the ego on every approach (major and minor roads), 60 s a trial (a "
                       "left turn from the minor road waits for gaps in both flows: at 40 s the expert timed out "
                       "in 23 of 80 such hard trials on networks/zebra, at 60 s in 3)")
TIERS = {
    "paper": Tier("paper", "follow", about="the paper's scenes as they are: agents ignore the ego at the junction "
                                           "(and follow it on a lane), no flows, no violators"),
    "reactive": _REACTIVE,
    "contested": replace(_REACTIVE, name="contested", contest=True,
                         about="the reactive tier with one more car in every trial timed to meet the ego where their "
                               "paths cross or join (within 0.6 s of when a driver keeping its speed would get there), "
                               "never giving way to it: where it has the way the ego must let it pass, where the ego "
                               "has the way it violates it, so a driver that does not look fails most trials from "
                               "every approach"),
}
"""The benchmark's traffic tiers; ``paper`` is the default."""


def check_tier(name: str) -> Tier:
    """The tier named ``name``; a one-line error naming the known ones otherwise."""
    if name not in TIERS:
        raise ConfigError(f"unknown --tier {name!r}; known: {', '.join(TIERS)}")
    return TIERS[name]


def _check_positive(obj, *names: str) -> None:
    for name in names:
        value = getattr(obj, name)
        if not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
            raise ConfigError(f"{type(obj).__name__}.{name} must be a positive number, got {value!r}")


MAX_FLOW_VPH = 3600.0
"""The highest flow per arm a configuration may ask for (one vehicle a second)."""
MAX_TIMEOUT_S = 3600.0
"""The longest trial (simulated seconds) a configuration may ask for."""


@dataclass(frozen=True)
class EgoConfig:
    """The ego vehicle: footprint, kinematic limits and the speed it wants to drive."""

    length_m: float = 4.5
    """Footprint length (m), bumper to bumper."""
    width_m: float = 1.8
    """Footprint width (m)."""
    wheelbase_m: float = 2.7
    """Axle distance of the bicycle model (m); the centre of gravity is midway."""
    max_steer_deg: float = 35.0
    """Front-wheel angle at steering input 1 (deg); positive input steers left."""
    max_accel_mps2: float = 3.0
    """Acceleration at throttle +1 (m/s^2)."""
    max_brake_mps2: float = 6.0
    """Deceleration at throttle -1 (m/s^2)."""
    max_speed_mps: float = 13.89
    """Speed cap of the model (m/s); the ego never reverses."""
    preferred_speed_mps: float = 8.0
    """Cruise speed v_pref (m/s); the feature v_err = v - v_pref."""

    def __post_init__(self) -> None:
        _check_positive(self, *(f.name for f in fields(self)))
        if self.max_steer_deg >= 80:
            raise ConfigError(f"EgoConfig.max_steer_deg must be below 80, got {self.max_steer_deg}")
        if self.preferred_speed_mps > self.max_speed_mps:
            raise ConfigError("EgoConfig.preferred_speed_mps must not exceed max_speed_mps")

    @property
    def max_steer_rad(self) -> float:
        return math.radians(self.max_steer_deg)

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class TrialConfig:
    """How one trial is simulated and judged."""

    step_length_s: float = 0.1
    """Simulation step (s)."""
    timeout_s: float = 40.0
    """A trial that has not ended after this much simulated time is a timeout (s)."""
    goal_past_junction_m: float = 25.0
    """The goal lies this far along the exit lane from the junction edge (m)."""
    goal_tolerance_m: float = 2.5
    """Success: the ego centre comes within this distance of the goal (m)."""
    off_route_m: float = 4.0
    """Off-route: the ego centre is farther than this from its reference path (m)."""
    lateral_resolution_m: float | None = None
    """SUMO sublane resolution (m). None (default) disables the sublane model: cars then
    queue behind bicycles, and SUMO steps about twice as fast (measured, 8 vehicles)."""
    agent_mode: str = "follow"
    """How the agents treat the ego (:data:`AGENT_MODES`). ``follow`` (default): every
    agent ignores the ego at the junction (it never yields to it), but an agent that
    comes up behind the ego on a lane follows it as SUMO's car-following model follows
    any leader. ``paper``: agents ignore the ego everywhere, as in the paper, so a
    follower drives into an ego that waits in its way. ``right-of-way``: agents treat the
    ego as SUMO's junction model treats any vehicle: they yield to it where it has the
    right of way (it comes from the major road, or from the right at a right_before_left
    junction) and it yields to them where they have it; each agent is a violator with
    probability :attr:`violators`."""
    violators: float = 0.0
    """``right-of-way`` only: the probability (per agent, drawn from the trial seed) that an
    agent ignores the ego at the junction, as in ``follow``: it drives on where it should
    yield to the ego. It still yields to the other agents (SUMO's ``jmIgnoreFoeProb`` would
    make it ignore every foe, agents crashing into each other, not the ego's problem)."""

    flow_vph: float = 0.0
    """Traffic that keeps coming: on every arm of the junction (the ego's included) vehicles
    arrive at this rate (per hour, Poisson arrivals drawn from the trial seed) through the
    whole trial, each entering at the start of its arm with a type from
    :data:`sumo_bridge.scenes.FLOW_TYPES` and a movement uniform over those its arm has; 0
    (default): only the scene's agents, all there from the start."""

    pedestrians_ph: float = 0.0
    """Pedestrians per hour arriving at every crossing of the junction (Poisson, from the
    trial seed), each walking over it from the sidewalk of one neighbouring road to the
    other's, in either direction; they have the way on the junction's zebra crossings
    (``author.py new --crossings``). 0 (default), or a junction without crossings: none."""

    contest: bool = False
    """One more car in every trial, timed to meet the ego: on a movement whose path crosses
    or joins the ego's, it reaches their conflict zone within a fraction of a second of
    when a driver that keeps its preferred speed would (:func:`sumo_bridge.scenes._contest`).
    It never gives way to the ego: where it has the way the ego must let it pass, where the
    ego has the way it violates it, so a driver that does not look fails most trials
    whoever has the way. False (default): the scene's agents, flows and pedestrians only."""

    def __post_init__(self) -> None:
        _check_positive(self, *(f.name for f in fields(self)
                                if f.name not in ("lateral_resolution_m", "agent_mode", "violators", "flow_vph",
                                                  "pedestrians_ph", "contest")))
        if not isinstance(self.contest, bool):
            raise ConfigError(f"TrialConfig.contest must be True or False, got {self.contest!r}")
        if isinstance(self.pedestrians_ph, bool) or not isinstance(self.pedestrians_ph, (int, float)) \
                or not 0.0 <= self.pedestrians_ph <= MAX_FLOW_VPH:
            raise ConfigError(f"TrialConfig.pedestrians_ph must be 0-{MAX_FLOW_VPH:.0f} pedestrians per hour and "
                              f"crossing, got {self.pedestrians_ph!r}")
        if isinstance(self.flow_vph, bool) or not isinstance(self.flow_vph, (int, float)) \
                or not 0.0 <= self.flow_vph <= MAX_FLOW_VPH:
            raise ConfigError(f"TrialConfig.flow_vph must be 0-{MAX_FLOW_VPH:.0f} vehicles per hour and arm, "
                              f"got {self.flow_vph!r}")
        if isinstance(self.violators, bool) or not isinstance(self.violators, (int, float)) or not 0.0 <= self.violators <= 1.0:
            raise ConfigError(f"TrialConfig.violators must be a probability in [0, 1], got {self.violators!r}")
        if self.violators and self.agent_mode != "right-of-way":
            raise ConfigError("TrialConfig.violators needs agent_mode 'right-of-way' (in the other modes every "
                              "agent ignores the ego at the junction)")
        if self.agent_mode not in AGENT_MODES:
            raise ConfigError(f"TrialConfig.agent_mode must be one of {', '.join(AGENT_MODES)}, got {self.agent_mode!r}")
        if self.lateral_resolution_m is not None:
            _check_positive(self, "lateral_resolution_m")
        if self.step_length_s > 1.0:
            raise ConfigError(f"TrialConfig.step_length_s must be at most 1 s, got {self.step_length_s}")
        if self.timeout_s > MAX_TIMEOUT_S:
            raise ConfigError(f"TrialConfig.timeout_s must be at most {MAX_TIMEOUT_S:.0f} s (an hour of simulated "
                              f"time), got {self.timeout_s}")

    @property
    def max_steps(self) -> int:
        return int(round(self.timeout_s / self.step_length_s))

    def to_dict(self) -> dict:
        return asdict(self)
