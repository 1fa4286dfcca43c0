"""What importing an OpenSim model costs: the import of a model of many muscles, and the real-time
factor of the shipped upper limb against its hand-written twin.

* import: `body.load_model` (read the XML, translate) and building the DART body, of a model made
  here with the `opensim` API: the shipped upper limb with its muscles copied until there are
  `--muscles` of them (each copy's points shifted a little).
* real time: the shipped upper limb (upper_limb.osim: a three-axis shoulder as a chain of three
  DART joints and two massless bones, OpenSim's wraps and a conditional point) and its twin written
  in the platform's own YAML (a ball shoulder, fixed points, the triceps over an inline cylinder):
  the same DOF, bones that move, muscles, and the same Hill muscle FMUs, stepped in one process for
  `--duration` s. The twin's paths are the platform's own, not OpenSim's: the figure compares the
  cost of what the import builds.

    python bench/osim_body.py [--muscles 50] [--duration 3] [--repeat 5] [--json out.json]

JSON: `import_s` (median), `import_all_s`, `build_s`, `muscles`, `rtf_osim`, `rtf_yaml` (medians),
`rtf_ratio` (osim / yaml, the median of the runs' ratios, each pair run back to back), `repeat`,
`duration_s`.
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
from body.model import rpy_matrix  # noqa: E402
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
    """The upper limb as a platform YAML model: a ball shoulder, its bones, its muscles' points."""
    import yaml

    m = load_model(OSIM)
    data = m.model_dump(mode="json", exclude_defaults=True)
    bones = [b for b in data["bones"] if b["mass"] > 0 or b["name"] == "thorax"]
    first = next(b for b in data["bones"] if b["joint"]["type"] != "weld")  # the shoulder's first axis
    humerus = next(b for b in bones if b["name"] == "humerus")
    humerus["parent"] = first["parent"]
    humerus["joint"] = {"type": "ball", "origin": first["joint"].get("origin", [0, 0, 0])}
    for b in bones:
        b.pop("collide", None)
    muscles = []
    for mu in data["muscles"]:
        path = [{"bone": p["bone"], "at": p["at"]} for p in mu["path"]]
        if mu.get("wraps"):
            s = mu["wraps"][0]["surface"]
            lo, hi = mu["wraps"][0].get("range", (1, len(path)))
            axis = [float(x) for x in rpy_matrix(s.get("rpy", [0, 0, 0]))[:, 2]]
            center = s.get("center", [0, 0, 0])
            wrap = {
                "bone": s["bone"],
                "type": "cylinder",
                "center": center,
                "radius": s["radius"],
                "axis": axis,
            }
            path.insert(lo, {"wrap": wrap})
        muscles.append({"name": mu["name"], "path": path})
    doc = {"name": "upper_limb_yaml", "gravity": data["gravity"], "bones": bones, "muscles": muscles}
    out.write_text(yaml.safe_dump(doc, sort_keys=False))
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
        twin = yaml_twin(Path(tmp) / "upper_limb.yaml")
        ratios, rtf_o, rtf_y = [], [], []
        for _ in range(a.repeat):
            o, y = rtf(OSIM, a.duration), rtf(twin, a.duration)
            rtf_o.append(o)
            rtf_y.append(y)
            ratios.append(o / y)
    out = {
        "muscles": n,
        "import_s": statistics.median(times),
        "import_all_s": times,
        "build_s": build_s,
        "rtf_osim": statistics.median(rtf_o),
        "rtf_yaml": statistics.median(rtf_y),
        "rtf_ratio": statistics.median(ratios),
        "repeat": a.repeat,
        "duration_s": a.duration,
    }
    print(f"import of {n} muscles: {out['import_s']:.3f} s (median of {a.repeat}); DART body {build_s:.3f} s")
    rtfs = f"upper_limb.osim x{out['rtf_osim']:.1f}, its YAML twin x{out['rtf_yaml']:.1f}"
    print(f"real time: {rtfs}, ratio {out['rtf_ratio']:.2f}")
    if a.json:
        write_json(a.json, out)


if __name__ == "__main__":
    main()
