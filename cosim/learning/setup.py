"""What every learning tool builds from a learning scenario, in one public place.

A learning run, the ceiling optimiser, the experiment and a notebook all need the same pieces:
the learner's config with the scenario's target zone filled in, the seed actions as a run builds
them (mirrored into canonical space where the run mirrors), a learner, a way to play an action at
a target (in this process, or by a worker), the bounds of the flat action vector and the reward
and outcome of a trial. `LearningSetup.from_scenario` gives them; nothing here starts a bus.

    setup = LearningSetup.from_scenario(load_scenario("scenarios/reach_learning_2d.yaml"))
    learner = setup.learner()
    play = setup.player()                      # in-process physics (imports the engine)
    rng = setup.target_rng()
    learner.run_presentation(setup.canonical(setup.sample_target(rng))[0], play)  # the learner's side
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from common.errors import InputError
from learner.action import Action, vector_bounds
from learner.config import LearnerConfig
from learner.loop import Learner, TrialResult
from learner.mirror import Mirror
from learner.reward import Reward, score_trial
from learner.seeds import SeedAction, SeedTemplate, build_seed_actions, random_templates


def muscle_names(scenario) -> list[str]:
    from body import load_model  # the model schema only: no engine

    return [m.name for m in load_model(scenario.body.model).muscles]


def target_zone(scenario) -> tuple[np.ndarray, float]:
    spec = scenario.learning
    if spec.zone is not None:
        return np.array(spec.zone.center, dtype=float), float(spec.zone.radius)
    from body import load_model

    t = scenario.body.target or getattr(load_model(scenario.body.model), "target", None)
    if t is None:
        raise InputError(
            scenario.source,
            "learning.zone",
            "expected a target zone (learning.zone, body.target or the model's target)",
        )
    return np.array(t.zone_center, dtype=float), float(t.zone_radius)


def sample_target(rng: np.random.Generator, center: np.ndarray, radius: float, planar: bool) -> np.ndarray:
    """Uniform in the zone: a ball, or its disc in the x-z plane for a planar body."""
    while True:
        d = rng.uniform(-1.0, 1.0, size=3)
        if planar:
            d[1] = 0.0
        if d @ d <= 1.0:
            return center + radius * d


def load_seed_templates(path: Path) -> list[SeedTemplate]:
    import yaml

    try:
        raw = yaml.safe_load(Path(path).read_text())
        return [SeedTemplate.model_validate(t) for t in (raw["seeds"] if isinstance(raw, dict) else raw)]
    except Exception as e:  # one line naming the file
        raise InputError(
            path,
            "seeds",
            f"expected a list of seed co-activations over the model's muscles: {e}".splitlines()[0],
        ) from None


@dataclass
class LearningSetup:
    """The learning pieces of one scenario (module docstring)."""

    scenario: object
    names: list[str]
    zone_center: np.ndarray
    zone_radius: float
    cfg: LearnerConfig
    planar: bool
    mirror: Mirror | None

    @classmethod
    def from_scenario(cls, scenario) -> LearningSetup:
        scenario.learning_spec("for learning")
        names = muscle_names(scenario)
        c, r = target_zone(scenario)
        # The zone is the problem-state space: proximity is scaled by its diameter, and reappraisal
        # may only pair an action with a target inside it (else the learner would "serve" the
        # hand's resting place with a bottle put where the hand already is).
        planar = scenario.body.engine == "pymunk"
        cfg = scenario.learning.learner_config().model_copy(
            update={
                "target_zone_diameter_m": 2 * r,
                "zone_planar": planar,
                "target_zone_center_m": tuple(float(x) for x in c),
            }
        )
        mirror = (
            Mirror.for_body(names, c[1])
            if scenario.learning.nearest_hand == "mirror" and not planar
            else None
        )
        return cls(scenario, names, c, r, cfg, planar, mirror)

    @property
    def seed(self) -> int:
        return int(self.scenario.seed)

    # --- targets and seeds -----------------------------------------------------------------------
    def target_rng(self) -> np.random.Generator:
        """The Generator a run draws its presented targets from."""
        return np.random.default_rng([self.seed, 7])

    def sample_target(self, rng: np.random.Generator) -> np.ndarray:
        """A target in world space, uniform in the zone."""
        return sample_target(rng, self.zone_center, self.zone_radius, self.planar)

    def seeds(self) -> list[SeedAction] | None:
        """The seed actions as a run builds them, in canonical space; None: the learner's own
        random ones (`learning.seeds: random` or no seed file)."""
        spec = self.scenario.learning
        rng = np.random.default_rng([self.seed, 11])
        if spec.seeds == "random":
            tpls = random_templates(self.names, self.cfg.n_seed_designed, rng, self.cfg.n_stages)
        elif spec.seeds is None:
            return None
        else:
            tpls = load_seed_templates(spec.seeds)
        try:
            seeds = build_seed_actions(tpls, self.names, self.cfg, rng)
        except ValueError as e:
            raise InputError(spec.seeds, "seeds", str(e)) from None
        if self.mirror is not None:
            seeds = [replace(s, action=self.mirror.to_canonical_seed(s.action)) for s in seeds]
        return seeds

    def played_seeds(self) -> list[SeedAction]:
        """The seed actions a run plays first: the scenario's, or the learner's own random ones."""
        seeds = self.seeds()
        return seeds if seeds is not None else self.learner().pending_seeds

    def learner(self):
        """A fresh learner: the paper's over every muscle, or over the synergies of phase 2."""
        spec = self.scenario.learning
        if spec.synergies is None:
            return Learner(
                self.cfg, len(self.names), self.seed, seed_actions=self.seeds(), motor_names=self.names
            )
        from learner.synergies import SynergyBasis
        from learner.synergy_learner import SynergyLearner

        try:
            basis = SynergyBasis.load(spec.synergies)
        except (ValueError, KeyError, json.JSONDecodeError) as e:
            raise InputError(
                spec.synergies, "synergies", f"expected a synergy file from `cosim synergies`: {e}"
            ) from None
        if list(basis.muscles) != self.names:
            raise InputError(
                spec.synergies, "muscles", f"expected the muscles of {self.scenario.body.model.name}"
            )
        return SynergyLearner(self.cfg, basis, self.seed, seed_actions=self.seeds(), motor_names=self.names)

    # --- trials ---------------------------------------------------------------------------------
    def job(self, target, action: Action, flip: bool) -> dict:
        """A trial request as a worker takes it: the world target and the action to play there."""
        m = self.mirror
        return {
            "target": (m.point(target) if flip else np.asarray(target)).tolist(),
            "action": (m.action(action) if flip else action).to_dict(),
        }

    def result(self, raw: dict, flip: bool) -> TrialResult:
        """A trial's raw result as the learner sees it (mirrored back to the canonical side)."""
        if raw.get("failed"):
            return TrialResult.failure(raw.get("reason") or "trial failed")
        c = raw.get("contact")
        hands = np.array(raw.get("hand_positions") or [], dtype=float).reshape(-1, 3)
        return TrialResult(
            distances=np.array(raw["distances"]),
            contact_speed=None if c is None else c["speed_m_s"],
            hand_positions=self.mirror.point(hands) if flip and self.mirror is not None else hands,
        )

    def canonical(self, world_target) -> tuple[np.ndarray, bool]:
        """The target the learner sees, and whether it was mirrored into canonical space."""
        t = np.asarray(world_target, dtype=float)
        return (t.copy(), False) if self.mirror is None else self.mirror.canonical(t)

    def player(self, runner=None) -> Callable[[np.ndarray, Action], TrialResult]:
        """play(canonical_target, action) -> TrialResult on in-process physics (a `TrialRunner`,
        built here unless given; it imports the engine). By symmetry a canonical target is played
        on the canonical side."""
        if runner is None:
            from cosim.learning.trial import TrialRunner

            runner = TrialRunner(self.scenario)

        def play(target, action: Action) -> TrialResult:
            return self.result(runner.run(np.asarray(target, dtype=float), action), False)

        play.runner = runner
        return play

    # --- the flat action vector and the reward ---------------------------------------------------
    def action_bounds(self, n_motors: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(low, high) of every entry of the flat action vector (learner.action's layout)."""
        return vector_bounds(self.cfg, n_motors or len(self.names))

    def score(self, result: TrialResult, mean_zonal: float | None = None) -> tuple[Reward, str]:
        """The reward and the outcome of a trial (failed: nothing, "none"), as the learner scores it."""
        return score_trial(result, self.cfg, mean_zonal)

    def judge(self, result: TrialResult) -> tuple[float, str, float | None]:
        """(total reward, strike|touch|zonal|none, contact speed) of a trial, for a tool that has no
        running zonal mean (the ceiling, the environments, the baselines)."""
        r, o = self.score(result)
        speed = None if result.failed or result.contact_speed is None else abs(result.contact_speed)
        return r.total, ("zonal" if o.endswith("zonal") else o), speed
