"""Real-time factor of a torso run at a 3 ms step, in one process and with the FMU host split off.

Runs the same scenario twice in one invocation (side by side, so the ratio is meaningful on a
shared machine): all participants in one process, then the FMU host in its own process over
zenoh tcp loopback. Prints a table; `--json FILE` writes `rtf_in_process`, `rtf_split`.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from cosim.master import run  # noqa: E402
from cosim.scenario import load_scenario  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--scenario", default=str(ROOT / "scenarios" / "torso_reach_scripted.yaml"))
    ap.add_argument("--duration", type=float, default=3.0, help="simulated seconds per run")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    path = Path(args.scenario)
    if not path.is_file():
        path = ROOT / "scenarios" / "torso_ready_hold.yaml"
    sc = load_scenario(path)
    steps = int(round(args.duration / sc.step))
    sc = sc.model_copy(update={"duration": steps * sc.step})
    out = {"scenario": sc.name, "step_s": sc.step, "sim_time_s": steps * sc.step}
    rows = []
    for label, procs in (("in_process", []), ("split", ["fmu"])):
        with tempfile.TemporaryDirectory() as d:
            s = run(sc, Path(d), processes=procs, progress=False, rrd=False)
        out[f"rtf_{label}"] = s["real_time_factor"]
        out[f"participants_{label}"] = s["participant_wall_time_s"]
        rows.append((label, s["real_time_factor"], s["participant_wall_time_s"]))
    print(f"{sc.name}: {steps} steps of {sc.step * 1e3:g} ms ({sc.body.engine}, {s['body']['dofs']} DOF, "
          f"{s['body']['muscles']} muscles)")
    print(f"{'mode':<12}{'x real time':>12}   wall per participant (s)")
    for label, rtf, parts in rows:
        print(f"{label:<12}{rtf:>12.2f}   " + ", ".join(f"{k} {v:.2f}" for k, v in parts.items()))
    if args.json:
        args.json.write_text(json.dumps(out, indent=2) + "\n")


if __name__ == "__main__":
    main()
