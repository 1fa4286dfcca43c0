"""Learner variants against each other, over several seeds, in this process's physics (no bus).

Each variant is a set of overrides of the scenario's learner config (`key=value`, YAML values;
`seeds=random` swaps the designed seed co-activations for random ones, `preset=paper` applies a
`learning.preset` under the variant's other overrides). Every (variant, seed) is
one whole learning run, played in-process with `LearningSetup.player`, so a study of the planar
arm takes minutes. Printed and written as JSON: strike+touch and touch per stage (six equal
stages of the learning presentations, first trials), mean and s.d. over the seeds, and the final
store's diagnostics (coverage, distinct actions, NMF synergies for 90 % VAF).

    python bench/learning_study.py --scenario scenarios/reach_learning_2d.yaml --presentations 300 \\
        --seeds 0 1 2 3 --variant paper: --variant local:proximity_neighbours=4 --json study.json
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

STAGES = 6


def parse_variant(text: str) -> tuple[str, dict]:
    name, _, rest = text.partition(":")
    over = {}
    for item in filter(None, rest.split(",")):
        k, _, v = item.partition("=")
        over[k.strip()] = yaml.safe_load(v)
    return name, over


def variant_scenario(path: str, over: dict, seed: int, presentations: int):
    from cosim.scenario import load_scenario
    from learner.config import LearnerConfig

    sc = load_scenario(Path(path))
    over = dict(over)
    learning = {"presentations": presentations}
    if "seeds" in over:
        learning["seeds"] = over.pop("seeds")
    if "preset" in over:  # a preset's fields (learner.config.PRESETS) under the variant's own
        over = LearnerConfig.with_preset(over.pop("preset"), over)
    learning["config"] = LearnerConfig.model_validate({**sc.learning.config.model_dump(), **over})
    return sc.model_copy(update={"seed": seed, "learning": sc.learning.model_copy(update=learning)})


def run_one(args: tuple[str, str, dict, int, int]) -> dict:
    path, name, over, seed, presentations = args
    from cosim.learning_setup import LearningSetup
    from learner.synergies import coactivation_patterns, seed_patterns

    from cosim.scenario import load_scenario

    sc = variant_scenario(path, over, seed, presentations)
    base = load_scenario(Path(path)).learning.config.model_dump()
    changed = {k: v for k, v in sc.learning.config.model_dump().items() if base[k] != v}  # what the run changed
    setup = LearningSetup.from_scenario(sc)
    learner, play, rng = setup.learner(), setup.player(), setup.target_rng()
    t0 = time.perf_counter()
    n_seeds = len(learner.pending_seeds)
    seed_outcomes = []
    for i in range(n_seeds + presentations):
        recs = learner.run_presentation(setup.canonical(setup.sample_target(rng))[0], play)
        if i < n_seeds:
            seed_outcomes.append(recs[0].outcome)
    play.runner.close()
    outcomes = [o for o, _ in learner.history]
    rewards = [r for _, r in learner.history]
    stages = []
    for span in np.array_split(np.arange(len(outcomes)), STAGES):
        o = [outcomes[i] for i in span]
        stages.append({"strike_touch": sum(x in ("strike", "touch") for x in o) / len(o),
                       "touch": o.count("touch") / len(o), "none": o.count("none") / len(o),
                       "reward": float(np.mean([rewards[i] for i in span]))})
    X, _ = coactivation_patterns(getattr(learner, "motor_store", lambda: learner.store)())
    k90 = nmf_k90(X)
    # the same count for the seed co-activations the run started from: how many the store could keep
    seeds_k90 = nmf_k90(seed_patterns(setup.played_seeds())[0])
    diag = learner.diagnostics()
    re = {o: sum(st["reappraisal"][o] for k, st in learner.stats.items() if k != "seeding") for o in ("strike", "touch")}
    n_re = sum(sum(st["reappraisal"].values()) for k, st in learner.stats.items() if k != "seeding")
    row = {"variant": name, "seed": seed, "config": changed, "stages": stages, "wall_s": time.perf_counter() - t0,
           "reappraisal_touch": re["touch"] / max(1, n_re), "reappraisal_strike": re["strike"] / max(1, n_re),
            "seeds_strike_touch": sum(x in ("strike", "touch") for x in seed_outcomes) / max(1, n_seeds),
            "coverage": diag["coverage"], "distinct_actions": diag["distinct_actions"],
            "weight_pairwise_rms": diag["weight_pairwise_rms"], "origin": diag["origin"], "nmf_k90": k90,
            "seeds_nmf_k90": seeds_k90,
            "outcomes": outcomes}  # each learning presentation's first-trial outcome: any window can be recomputed
    st = " ".join(f"{x['strike_touch'] * 100:3.0f}" for x in stages)
    print(f"  {name} seed {seed}: strike+touch {st} touch6 {stages[-1]['touch'] * 100:.0f} "
          f"(reappraisals touch {row['reappraisal_touch'] * 100:.0f} %) coverage {row['coverage']:.2f} "
          f"distinct {row['distinct_actions']} NMF k90 {row['nmf_k90']} (seeds {seeds_k90}) {row['wall_s']:.0f} s",
          flush=True)
    return row


def nmf_k90(X: np.ndarray) -> int:
    """The fewest uncentred NMF synergies that account for 90 % of |X|^2: the VAF criterion's floor
    alone (learner.synergies.vaf_criterion with no plateau test)."""
    from learner.synergies import nmf_curve, vaf_criterion

    return vaf_criterion(nmf_curve(X, k_max=min(X.shape[1], 16)), threshold=0.9, gain=np.inf)["k"]


def summarise(runs: list[dict]) -> dict:
    def ms(xs):
        return [float(np.mean(xs)), float(np.std(xs))]

    out = {"n": len(runs), "seeds": [r["seed"] for r in runs]}
    for key in ("strike_touch", "touch", "reward"):
        out[key] = [ms([r["stages"][s][key] for r in runs]) for s in range(STAGES)]
    for key in ("seeds_strike_touch", "reappraisal_touch", "reappraisal_strike", "coverage", "distinct_actions", "weight_pairwise_rms", "nmf_k90",
                "seeds_nmf_k90"):
        out[key] = ms([r[key] for r in runs])
    out["designed_kept"] = ms([r["origin"].get("designed", 0) + r["origin"].get("variation", 0) for r in runs])
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="scenarios/reach_learning_2d.yaml")
    ap.add_argument("--presentations", type=int, default=300)
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3])
    ap.add_argument("--variant", action="append", default=None, help="name:key=value,... (repeatable)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--json", type=Path)
    a = ap.parse_args()
    variants = [parse_variant(v) for v in (a.variant or ["scenario:"])]
    jobs = [(a.scenario, n, o, s, a.presentations) for n, o in variants for s in a.seeds]
    with ProcessPoolExecutor(a.jobs) as ex:
        runs = list(ex.map(run_one, jobs))
    result = {"scenario": a.scenario, "presentations": a.presentations, "variants": {}}
    for name, over in variants:
        mine = [r for r in runs if r["variant"] == name]
        result["variants"][name] = {"overrides": over, **summarise(mine), "runs": mine}
    for name, v in result["variants"].items():
        st = " ".join(f"{m * 100:4.0f}±{s * 100:<3.0f}" for m, s in v["strike_touch"])
        print(f"{name:24s} strike+touch by stage {st} | touch6 {v['touch'][-1][0] * 100:4.1f}±{v['touch'][-1][1] * 100:.1f}"
              f" | cov {v['coverage'][0]:.2f} distinct {v['distinct_actions'][0]:.0f} k90 {v['nmf_k90'][0]:.1f}"
              f" (seeds {v['seeds_nmf_k90'][0]:.1f}) seeds-kept {v['designed_kept'][0]:.0f}")
    if a.json:
        a.json.write_text(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
