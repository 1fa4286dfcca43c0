"""What importing an OpenSim model costs: the import of a model of many muscles, and the real-time
factor of the shipped upper limb against its hand-written twin.

* import: `body.load_model` (read the XML, translate) and building the DART body, of a model made
  here with the `opensim` API: the shipped upper limb with its muscles copied until there are
  `--muscles` of them (each copy's points shifted a little).
* real time: the shipped upper limb (upper_limb.osim: its three-axis shoulder a universal and a
  revolute DART joint with a massless bone between) against two twins written in the platform's
  own YAML: the same bones, paths, Hill muscle FMUs and elbow limit with a ball for the shoulder
  (no coordinates, so no shoulder limits), and the imported model itself written out as YAML (the
  same joints, coordinates and limits: what the import costs). All are stepped in one process for
  `--duration` s, back to back, `--repeat` times; also the body's step alone, at a fixed tension.

    python bench/osim_body.py [--muscles 50] [--duration 3] [--repeat 5] [--json out.json]

JSON: `import_s` (median), `import_all_s`, `build_s`, `muscles`, `rtf_osim`, `rtf_yaml` (medians),
`rtf_ratio` (osim / yaml, the median of the runs' ratios, each pair run back to back),
`body_step_us_osim`, `body_step_us_yaml`, `body_step_ratio` (yaml µs / osim µs); the same with
`_same` for the YAML of the same joints (`rtf_same`, `rtf_ratio_same`, `body_step_us_same`,
`body_step_ratio_same`); `repeat`, `duration_s`.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from body import load_body, load_model  # noqa: E402
from common.files import write_json  # noqa: E402
from cosim.fmu_host import FmuHost  # noqa: E402
from cosim.scenario import load_scenario, scenario_path  # noqa: E402

OSIM = ROOT / "body" / "models" / "upper_limb.osim"


def many_muscles(n: int, out: Path) -> Path:
    """The upper limb with its muscles copied until it has `n` (needs `opensim`)."""
    import opensim as osim

    osim.Logger.removeFileSink()
    osim.Logger.setLevelString("warn")
    model = osim.Model(str(OSIM))
    muscles = [model.getMuscles().get(i) for i in range(model.getMuscles().getSize())]
    k = 0
    while model.getMuscles().getSize() < n:
        m = muscles[k % len(muscles)].clone()
        m.setName(f"{muscles[k % len(muscles)].getName()}_{k}")
        pps = m.updGeometryPath().updPathPointSet()
        for i in range(pps.getSize()):
            p = osim.PathPoint.safeDownCast(pps.get(i))
            if p is not None:
                loc = p.get_location()
                p.set_location(osim.Vec3(loc.get(0) + 0.001 * (k + 1), loc.get(1), loc.get(2)))
        model.addForce(m)
        model.finalizeConnections()
        muscles = [model.getMuscles().get(i) for i in range(len(muscles))]
        k += 1
    model.printToXML(str(out))
    return out


def timed_import(path: Path, repeat: int) -> tuple[list[float], float, int]:
    """Seconds to load_model `path`, per repeat; seconds to build its DART body; muscle count."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        model = load_model(path)
        times.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    load_body(path)
    return times, time.perf_counter() - t0, len(model.muscles)


def yaml_twin(out: Path) -> Path:
    """The upper limb as a platform YAML model: the same bones, paths (points, conditional point,
    OpenSim's wrap), Hill properties and elbow limit, but a ball for the shoulder's three axes (and
    so no limit on its elevation)."""
    import yaml

    m = load_model(OSIM)
    data = m.model_dump(mode="json", exclude_defaults=True)
    bones = [b for b in data["bones"] if b["mass"] > 0 or b["name"] == "thorax"]
    first = next(b for b in data["bones"] if b["joint"]["type"] != "weld")  # the shoulder's first axis
    humerus = next(b for b in bones if b["name"] == "humerus")
    humerus["parent"] = first["parent"]
    humerus["joint"] = {"type": "ball", "origin": first["joint"].get("origin", [0, 0, 0])}
    elbow = next(c for c in data["coordinates"] if c["name"] == "elbow_flex")
    coordinates = [elbow | {"bone": "forearm"}]
    doc = {
        "name": "upper_limb_yaml",
        "gravity": data["gravity"],
        "bones": bones,
        "muscles": data["muscles"],
        "coordinates": coordinates,
        "limit_forces": [f for f in data.get("limit_forces", []) if f["coordinate"] == "elbow_flex"],
    }
    out.write_text(yaml.safe_dump(doc, sort_keys=False))
    return out


def same_joints(out: Path) -> Path:
    """The imported upper limb written out as the platform's YAML: the same joints, coordinates,
    limits and paths."""
    import yaml

    data = load_model(OSIM).model_dump(mode="json", exclude_defaults=True)
    out.write_text(yaml.safe_dump(data, sort_keys=False))
    return out


def rtf(model: Path, duration: float) -> float:
    """Real-time factor of the upper_limb_hill scenario's chain on `model`, in one process."""
    sc = load_scenario(scenario_path("upper_limb_hill"))
    sc = sc.model_copy(update={"body": sc.body.model_copy(update={"model": model})})
    body = load_body(model)
    host = FmuHost(sc, body.muscle_names)
    body.reset()
    L, v = body.muscle_state()
    host.init({"L0": L.tolist(), "v0": v.tolist()})
    drive = np.full(len(body.muscle_names), 0.05)
    n = int(round(duration / sc.step))
    t0 = time.perf_counter()
    for k in range(n):
        T = host.tensions(k, drive, L, v)
        body.step(T, sc.step)
        L, v = body.muscle_state()
    return duration / (time.perf_counter() - t0)


def body_step_us(model: Path, steps: int) -> float:
    """µs a body step takes alone, at 10 N in every muscle, from the ready pose."""
    body = load_body(model)
    body.reset()
    tension = np.full(body.n_muscles, 10.0)
    t0 = time.perf_counter()
    for _ in range(steps):
        body.step(tension, 0.003)
        body.muscle_state()
    return (time.perf_counter() - t0) / steps * 1e6


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--muscles", type=int, default=50, help="muscles of the imported model (default 50)")
    ap.add_argument("--duration", type=float, default=3.0, help="simulated s per real-time run (default 3)")
    ap.add_argument("--repeat", type=int, default=5, help="runs of each (default 5)")
    ap.add_argument("--json", type=Path, default=None, help="write the figures here")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        big = many_muscles(a.muscles, Path(tmp) / "many.osim")
        times, build_s, n = timed_import(big, a.repeat)
        models = {
            "osim": OSIM,
            "yaml": yaml_twin(Path(tmp) / "upper_limb.yaml"),
            "same": same_joints(Path(tmp) / "same_joints.yaml"),
        }
        rt = {k: [] for k in models}
        body = {k: [] for k in models}
        steps = max(1, int(round(a.duration / 0.003)))
        for _ in range(a.repeat):
            for k, path in models.items():
                rt[k].append(rtf(path, a.duration))
            for k, path in models.items():
                body[k].append(body_step_us(path, steps))
    rtf_o, rtf_y, body_o, body_y = rt["osim"], rt["yaml"], body["osim"], body["yaml"]
    ratios = [o / y for o, y in zip(rtf_o, rtf_y)]
    out = {
        "muscles": n,
        "import_s": statistics.median(times),
        "import_all_s": times,
        "build_s": build_s,
        "rtf_osim": statistics.median(rtf_o),
        "rtf_yaml": statistics.median(rtf_y),
        "rtf_ratio": statistics.median(ratios),
        "body_step_us_osim": statistics.median(body_o),
        "body_step_us_yaml": statistics.median(body_y),
        "body_step_ratio": statistics.median([y / o for o, y in zip(body_o, body_y)]),
        "rtf_same": statistics.median(rt["same"]),
        "rtf_ratio_same": statistics.median([o / y for o, y in zip(rtf_o, rt["same"])]),
        "body_step_us_same": statistics.median(body["same"]),
        "body_step_ratio_same": statistics.median([y / o for o, y in zip(body_o, body["same"])]),
        "repeat": a.repeat,
        "duration_s": a.duration,
    }
    print(f"import of {n} muscles: {out['import_s']:.3f} s (median of {a.repeat}); DART body {build_s:.3f} s")
    print(
        f"real time: upper_limb.osim x{out['rtf_osim']:.1f}; the ball twin x{out['rtf_yaml']:.1f} "
        f"(ratio {out['rtf_ratio']:.2f}); the same joints in YAML x{out['rtf_same']:.1f} "
        f"(ratio {out['rtf_ratio_same']:.2f})"
    )
    print(
        f"a body step alone: {out['body_step_us_osim']:.1f} µs; the ball twin "
        f"{out['body_step_us_yaml']:.1f} (speed ratio {out['body_step_ratio']:.2f}); the same joints "
        f"{out['body_step_us_same']:.1f} (speed ratio {out['body_step_ratio_same']:.2f})"
    )
    if a.json:
        write_json(a.json, out)


if __name__ == "__main__":
    main()
