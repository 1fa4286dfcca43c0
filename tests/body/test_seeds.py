"""The designed seed co-activations: ten two-stage SeedTemplates per body that use every muscle."""

from pathlib import Path

import pytest
import yaml

from body.model import load_model
from learner.config import LearnerConfig
from learner.seeds import SeedTemplate, build_seed_actions, unused_motors

MODELS = Path(__file__).resolve().parents[2] / "body" / "models"


@pytest.mark.parametrize("name", ["torso", "planar_arm"])
def test_seed_templates_cover_every_muscle(name):
    import numpy as np

    muscles = [m.name for m in load_model(MODELS / f"{name}.yaml").muscles]
    raw = yaml.safe_load((MODELS / f"{name}.seeds.yaml").read_text())
    tpls = [SeedTemplate.model_validate(t) for t in raw]
    assert len(tpls) == 10 and len({t.name for t in tpls}) == 10
    assert all(len(t.stages) == 2 for t in tpls)
    for t in tpls:
        for s in t.stages:
            assert set(s.weights) <= set(muscles), (t.name, set(s.weights) - set(muscles))
    assert unused_motors(tpls, muscles) == []
    seeds = build_seed_actions(tpls, muscles, LearnerConfig(), np.random.default_rng(0))
    assert len(seeds) == 30 and all(s.action.n_stages == 2 for s in seeds)
