"""Every bench still runs from the README's set-up and writes the JSON its README section names
(tiny sizes: the figures are not checked here, timings are never asserted; master_overhead's own
bit-identity checks are)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tests.cosim.conftest import short_learning

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
SMALL = "{small}"  # a bench's argument: the planar learning scenario at test size (conftest.short_learning)

BENCHES = [
    (
        "master_overhead.py",
        ["--steps", "20", "--repeat", "1", "--muscles", "4"],
        ["ours_step_us", "ours_python_step_us", "fmpy_step_us", "libcosim_step_us", "checks"],
    ),
    (
        "realtime.py",
        ["--duration", "0.03", "--unoptimised", "--mujoco"],
        [
            "rtf_in_process",
            "rtf_split",
            "rtf_split_free",
            "breakdown_us",
            "floor_us",
            "ratio_to_floor",
            "dart_no_self_collision_us",
            "mujoco_step_us",
            "step_over_mujoco",
            "unoptimised",
        ],
    ),
    (
        "bus_latency.py",
        ["--steps", "30", "--repeat", "1", "--gap-us", "0"],
        ["query_shared_us", "pubsub_shared_us", "query_free_us", "pubsub_free_us"],
    ),
    (
        "learning_throughput.py",
        ["--scenario", SMALL, "--presentations", "1", "--repeat", "1"],
        ["trials_per_s", "speedup", "busy", "steal", "projection"],
    ),
    ("soak.py", ["--trials", "64", "--sample-s", "0.2"], ["learner", "worker0", "exit_codes", "trials"]),
    (
        "learning_study.py",
        [
            "--scenario",
            SMALL,
            "--presentations",
            "6",
            "--seeds",
            "0",
            "--jobs",
            "1",
            "--variant",
            "final:",
            "--variant",
            "paper:preset=paper,new_sar_weight=0.5",
        ],
        ["scenario", "presentations", "variants"],
    ),
    ("env_overhead.py", ["--bodies", "planar", "--episodes", "1", "--repeat", "1"], ["episodes", "bodies"]),
    (
        "trial_loop.py",
        ["--scenario", str(SCENARIOS / "reach_learning_2d.yaml"), "--trials", "2"],
        ["trials", "steps", "us_per_step", "digest"],
    ),
    (
        "baselines.py",
        ["--body", "planar", "--budget", "40", "--seeds", "0", "--methods", "learner", "cma", "--jobs", "1"],
        ["body", "budget", "methods", "runs"],
    ),
    (
        "osim_body.py",
        ["--muscles", "8", "--duration", "0.05", "--repeat", "1"],
        ["muscles", "import_s", "build_s", "rtf_osim", "rtf_yaml", "rtf_ratio", "body_step_ratio"],
    ),
]
NEEDS = {"osim_body.py": "opensim"}  # a bench's extra (skipped without it)


@pytest.mark.parametrize("script,args,keys", BENCHES, ids=[b[0] for b in BENCHES])
def test_bench_runs_and_writes_its_json(script, args, keys, tmp_path):
    if script in NEEDS:
        pytest.importorskip(NEEDS[script])
    out, small = tmp_path / "bench.json", tmp_path / "scenario" / "reach_learning_2d.yaml"
    if SMALL in args:
        small.parent.mkdir()
        args = [str(short_learning(small.parent, name=small.name)) if a == SMALL else a for a in args]
    r = subprocess.run(
        [sys.executable, str(ROOT / "bench" / script), *args, "--json", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    data = json.loads(out.read_text())
    missing = [k for k in keys if k not in data]
    assert not missing, (missing, sorted(data))
    if script == "master_overhead.py":
        assert all(data["checks"].values()), data["checks"]
    if script == "realtime.py":  # DART alone, given the run's forces, ends where the run ended
        assert data["floor_replay_exact"] and data["unoptimised"]["floor_replay_exact"]
    if script == "learning_throughput.py":
        assert set(data["trials_per_s"]) == {"1", "2"} and all(v > 0 for v in data["trials_per_s"].values())
    if script == "soak.py":
        assert data["status"] == "completed" and data["exit_codes"]["learner"] == 0
    if script == "learning_study.py":
        v = data["variants"]
        assert set(v) == {"final", "paper"} and v["paper"]["overrides"] == {
            "preset": "paper",
            "new_sar_weight": 0.5,
        }
        assert v["final"]["runs"][0]["config"] == {}  # the preset's fields, the variant's own on top:
        assert v["paper"]["runs"][0]["config"] == {
            "proximity_neighbours": None,
            "replacement": "lowest_q",
            "new_sar_weight": 0.5,
        }
        assert all(len(x["strike_touch"]) == 6 and x["n"] == 1 for x in v.values())
        seeds_k90 = {r["seeds_nmf_k90"] for x in v.values() for r in x["runs"]}
        assert len(seeds_k90) == 1 and min(seeds_k90) >= 1  # the seeds', not the store's: the same for both
    if script == "env_overhead.py":
        assert (
            data["bodies"]["planar"]["ticks_per_episode"]
            == data["bodies"]["planar"]["raw_ticks_per_episode"]
            == 30
        )
    if script == "osim_body.py":
        assert data["muscles"] == 8
    if script == "trial_loop.py":
        assert data["trials"] == 2 and data["steps"] > 0 and len(data["digest"]) == 16
    if script == "baselines.py":
        assert set(data["methods"]) == {"learner", "cma"} and all(r["trials"] == 40 for r in data["runs"])
        assert all(len(v["strike_touch"]) == 10 for v in data["methods"].values())
    assert not list(SCENARIOS.glob(".*.yaml")) and not list(
        small.parent.glob(".*.yaml")
    )  # no variant file left beside the scenarios


def test_store_resolution_reads_a_frozen_learner_and_leaves_it_unchanged(tmp_path):
    """The probe plays a finished run's blends at fresh targets (here: a planar learner after its
    seeds and a few presentations) and reports terciles that cover every target, and every stored
    SAR at its own target."""
    from cosim.learning.scenario import load_scenario
    from cosim.learning.setup import LearningSetup

    scenario = short_learning(tmp_path)
    setup = LearningSetup.from_scenario(load_scenario(scenario))
    learner, play, rng = setup.learner(), setup.player(), setup.target_rng()
    while learner.seeding or learner.presentations < 4:
        learner.run_presentation(setup.canonical(setup.sample_target(rng))[0], play)
    state = learner.state_dict()
    run = tmp_path / "run"
    run.mkdir()
    (run / "checkpoint.json").write_text(json.dumps({"learner": state}))
    out = tmp_path / "res.json"
    r = subprocess.run(
        [
            sys.executable,
            str(ROOT / "bench" / "store_resolution.py"),
            str(run),
            "--scenario",
            str(scenario),
            "--targets",
            "6",
            "--oracle",
            "3",
            "--gain-scales",
            "0.9",
            "--stretches",
            "1.1",
            "--json",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    data = json.loads(out.read_text())
    assert sum(t["n"] for t in data["terciles"]) == 6 and len(data["rows"]) == 6
    from learner.reward import OUTCOMES

    assert all(row["blend"] in OUTCOMES and row["nearest"] in OUTCOMES for row in data["rows"])
    assert [h["id"] for h in data["home"]] == [
        s["id"] for s in state["store"]["sars"]
    ]  # every stored SAR, at home
    assert all(h["outcome"] in OUTCOMES for h in data["home"])
    home = data["at_home"]
    assert home["n"] == len(data["home"]) and 0.0 <= home["touch"] <= home["strike_touch"] <= 100.0
    assert (
        home["touches"]
        == sum(h["outcome"] == "touch" for h in data["home"])
        >= home["touches_after_the_base"]
    )
    # a contact at home means some part met the bottle (the planar body lists the bottle's contacts only)
    assert any(h["outcome"] in ("touch", "strike") for h in data["home"])
    assert all(
        h["first_met"] is not None and h["first_met"][1] == "bottle"
        for h in data["home"]
        if h["outcome"] in ("touch", "strike")
    )
    assert sum(home["first_met"].values()) == sum(h["first_met"] is not None for h in data["home"])
    assert json.loads((run / "checkpoint.json").read_text())["learner"] == json.loads(json.dumps(state))
    # the oracle: the nearest is played first, the best of more neighbours never touches less, and
    # the highest-Q pick is one of the oracle's plays, so it never beats the oracle
    assert all(
        len(row["nearest_alone"]) == len(row["nearest_q"]) == 3 and row["nearest_alone"][0] == row["nearest"]
        for row in data["rows"]
    )
    best, by_q = data["oracle_touch"], data["q_pick_touch"]
    nearest_touch = 100.0 * sum(row["nearest"] == "touch" for row in data["rows"]) / 6
    assert len(best) == len(by_q) == 3 and best[0] == by_q[0] == pytest.approx(nearest_touch)
    assert best == sorted(best) and all(q <= b for q, b in zip(by_q, best))
    # the gain scales: x1 is the unscaled blend itself, x0.9 a play of its own at every target
    assert set(data["by_gain"]) == {"0.9", "1.0"} and all(
        row["blend_gain"]["0.9"] in OUTCOMES for row in data["rows"]
    )
    blend_touch = 100.0 * sum(row["blend"] == "touch" for row in data["rows"]) / 6
    assert data["by_gain"]["1.0"][0] == pytest.approx(blend_touch)
    # the stretch: the same, over the durations
    assert set(data["by_stretch"]) == {"1.1", "1.0"} and all(
        row["blend_stretch"]["1.1"] in OUTCOMES for row in data["rows"]
    )
    assert data["by_stretch"]["1.0"] == data["by_gain"]["1.0"]


def test_the_oracle_and_the_highest_q_pick_count_what_they_say(monkeypatch):
    """Constructed rows: the oracle counts a target where any of the m nearest touches, the Q pick
    only where the highest-Q one of them does."""
    monkeypatch.syspath_prepend(str(ROOT / "bench"))
    from store_resolution import oracle_touch, q_pick_touch

    rows = [
        {"nearest_alone": ["strike", "touch", "none"], "nearest_q": [1.0, 2.0, 3.0]},
        {"nearest_alone": ["strike", "strike", "touch"], "nearest_q": [5.0, 1.0, 4.0]},
    ]
    assert oracle_touch(rows) == [0.0, 50.0, 100.0]
    assert q_pick_touch(rows) == [0.0, 50.0, 0.0]


def test_zone_regions_splits_outcomes_and_the_store_by_band(tmp_path):
    """A constructed run: strikes at the top of the zone and misses at its bottom in every stage,
    three stored targets of four at the top; the bands count them so, and the zone's own share of
    a band is the ball's (the cap above 0.4 R: 0.6^2 * 2.4 / 4 = 21.6 %)."""
    C, R = np.array([0.35, 0.0, 1.0]), 0.15  # reach_learning.yaml's zone
    run = tmp_path / "run"
    run.mkdir()
    top, bottom = C + [0, 0.02, 0.9 * R], C + [0, -0.02, -0.9 * R]
    recs = [
        {
            "kind": "proposal",
            "phase": "seeding",
            "presentation": 0,
            "target": bottom.tolist(),
            "outcome": "strike",
            "reward": 30.0,
        }
    ]
    for i in range(
        6
    ):  # rows as trials.jsonl holds them (cosim.studies.analysis.read_trials checks these fields)
        recs += [
            {
                "kind": "proposal",
                "phase": "learning",
                "presentation": 2 * i,
                "target": top.tolist(),
                "outcome": "strike",
                "reward": 30.0,
            },
            {
                "kind": "reappraisal",
                "phase": "learning",
                "presentation": 2 * i,
                "target": bottom.tolist(),
                "outcome": "touch",
                "reward": 60.0,
            },
            {
                "kind": "proposal",
                "phase": "learning",
                "presentation": 2 * i + 1,
                "target": bottom.tolist(),
                "outcome": "none",
                "reward": 0.0,
            },
        ]
    (run / "trials.jsonl").write_text("".join(json.dumps(r) + "\n" for r in recs))
    from learner.action import Action, Stage
    from learner.store import SARStore

    store = SARStore(4)  # a store as SARStore.save writes it (cosim.studies.analysis.load_store checks it)
    for t in (top, top, top, C):
        store.add(
            t,
            Action(
                tuple(Stage.make([0.1] * 36, 1.0, 1.0, [0.5] * 4, [0.1, 0.3, 0.6, 0.9]) for _ in range(2))
            ),
            30.0,
        )
    store.save(run / "store.json")
    out = tmp_path / "r.json"
    r = subprocess.run(
        [
            sys.executable,
            str(ROOT / "bench" / "zone_regions.py"),
            str(run),
            "--scenario",
            str(SCENARIOS / "reach_learning.yaml"),
            "--json",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    rows = {(x["axis"], x["band"]): x for x in json.loads(out.read_text())["regions"]}
    hi, lo, mid = (
        rows[("height z", ">= 0.4")],
        rows[("height z", "< -0.4")],
        rows[("height z", "-0.4 .. 0.4")],
    )
    assert [s["n"] for s in hi["stages"]] == [1] * 6 and all(s["strike_touch"] == 100.0 for s in hi["stages"])
    assert [s["n"] for s in lo["stages"]] == [1] * 6 and all(s["strike_touch"] == 0.0 for s in lo["stages"])
    assert all(s["n"] == 0 and s["strike_touch"] is None for s in mid["stages"])
    assert hi["stored_share"] == 75.0 and mid["stored_share"] == 25.0 and lo["stored_share"] == 0.0
    assert hi["zone_share"] == pytest.approx(21.6, abs=1.0) and mid["zone_share"] == pytest.approx(
        56.8, abs=1.5
    )
    lat = rows[("lateral |y|", "|y| < 0.4")]
    assert [s["n"] for s in lat["stages"]] == [2] * 6  # |y| = 0.13 R on both sides
    bad = subprocess.run(
        [
            sys.executable,
            str(ROOT / "bench" / "zone_regions.py"),
            str(tmp_path),
            "--scenario",
            str(SCENARIOS / "reach_learning.yaml"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert bad.returncode == 2 and "trials.jsonl" in bad.stderr and "Traceback" not in bad.stderr
    no_scenario = subprocess.run(
        [
            sys.executable,
            str(ROOT / "bench" / "zone_regions.py"),
            str(run),
            "--scenario",
            str(tmp_path / "missing.yaml"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert (
        no_scenario.returncode == 2
        and "missing.yaml" in no_scenario.stderr
        and "Traceback" not in no_scenario.stderr
    )
