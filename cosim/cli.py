"""The `cosim` command line. Input errors: one line, exit 2. Run faults: one line, exit 1."""

from __future__ import annotations

import itertools
import sys
from pathlib import Path

import click

from cosim.errors import InputError, RunError, Terminated
from learner.synergies import CRITERIA


def _fail(msg: str, code: int) -> None:
    click.echo(f"cosim: error: {msg}", err=True)
    _exit(code)


def _exit(code: int) -> None:
    """sys.exit, except after an FMU that runs an interpreter of its own (needsExecutionTool: a
    pythonfmu one) was loaded in this process: its library's teardown after Python's own can
    corrupt the heap (PythonFMU#213; seen here as 'corrupted double-linked list' at exit, about
    one run in 20 to 100). Then Python's exit handlers run, the streams are flushed, and the
    process ends without finalizing the interpreter."""
    slave = sys.modules.get("fmus.slave")
    if slave is None or not slave.execution_tool_loaded():
        sys.exit(code)
    import atexit
    import logging
    import os

    atexit._run_exitfuncs()
    logging.shutdown()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


def _scenario(path: str, seed: int | None, physics: bool = True):
    from cosim.scenario import load_scenario

    sc = load_scenario(Path(path), physics=physics)
    return sc if seed is None else sc.model_copy(update={"seed": seed})


def _parts(value: str | None, option: str) -> list[str] | None:
    if value is None:
        return None
    parts = [p for p in value.split(",") if p]
    for p in parts:
        if p not in ("fmu", "body"):
            raise click.BadParameter(f"expected a comma-separated list of fmu, body; got {p!r}", param_hint=option)
    return parts


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
def cli() -> None:
    """Co-simulation of muscle-driven robots: C FMUs, DART/pymunk bodies, a zenoh bus, rerun logs."""


def _new_run_dir(name: str, root: Path = Path("runs")) -> Path:
    """ROOT/NAME, or ROOT/NAME-2, NAME-3, ... when taken: always a new folder (made here, so two
    runs started together never share one), never an earlier run's."""
    root.mkdir(parents=True, exist_ok=True)
    for k in itertools.count(1):
        d = root / (name if k == 1 else f"{name}-{k}")
        try:
            d.mkdir()
            return d
        except FileExistsError:
            continue


def _log_beside_bars(progress: bool):
    """A log line to stderr; with progress bars on, above them (tqdm.write) rather than through them."""
    if not progress:
        return lambda m: click.echo(m, err=True)
    from tqdm import tqdm

    return lambda m: tqdm.write(m, file=sys.stderr)


@cli.command()
@click.argument("scenario", type=click.Path(dir_okay=False))
@click.option("--out", "out", type=click.Path(file_okay=False), default=None,
              help="Output folder (run.rrd, summary.json); default: a new runs/<scenario name>[-N].")
@click.option("--seed", type=click.IntRange(min=0), default=None, help="Override the scenario's seed.")
@click.option("--split", default=None, help="Participants to run in their own processes over zenoh: fmu,body.")
@click.option("--external", default=None, help="Participants started by hand with `cosim host` (waited for).")
@click.option("--key", default=None, help="Bus key for this run (needed with --external).")
@click.option("--workers", type=click.IntRange(min=1, max=64), default=None, help="Trial workers (learning scenarios).")
@click.option("--resume", is_flag=True, help="Continue a learning run from OUT's last checkpoint.")
@click.option("--no-progress", is_flag=True, help="No progress bar.")
def run(scenario, out, seed, split, external, key, workers, resume, no_progress) -> None:
    """Run SCENARIO and write OUT/run.rrd and OUT/summary.json (a learning scenario: its learner and
    workers, OUT/learning.rrd, OUT/summary.json, OUT/figure8.png). Without --out, OUT is a new
    folder runs/<scenario name> (runs/<name>-2, -3, ... if that exists), printed at the start."""
    from cosim.master import run as run_master

    if out is None and resume:
        raise click.UsageError("--resume needs --out DIR: the folder of the run to continue")
    sc = _scenario(scenario, seed)
    if out is None:
        out = _new_run_dir(sc.name)
        click.echo(f"{sc.name}: writing to {out}", err=True)
    if sc.learning is not None:
        from cosim.launch import run_learning

        s = run_learning(sc, Path(out), workers=workers or sc.learning.workers, resume=resume,
                         progress=not no_progress, seed=seed)
        last = s["outcomes_by_stage"][-1]
        click.echo(f"{sc.name}: {s['presentations']} presentations, last stage strike {last['strike']:.0%} "
                   f"touch {last['touch']:.0%} -> {Path(out) / 'summary.json'}")
        return
    s = run_master(sc, Path(out), processes=_parts(split, "--split"), external=_parts(external, "--external") or [],
                   progress=not no_progress, run_key=key, log=_log_beside_bars(not no_progress))
    if s["status"] == "ended_by_fmu":  # a clean end an FMU asked for: one line naming it and the time
        click.echo(f"{sc.name}: ended by {s['ended_by']['message']}", err=True)
    click.echo(f"{sc.name}: {s['steps']} steps, {s['sim_time_s']:.3f} s simulated in {s['wall_time_s']:.2f} s "
               f"(x{s['real_time_factor']:.1f} real time) -> {Path(out) / 'summary.json'}")


@cli.command()
@click.argument("role", type=click.Choice(["fmu", "body"]))
@click.argument("scenario", type=click.Path(dir_okay=False))
@click.option("--connect", required=True, help="The master's zenoh endpoint, e.g. tcp/127.0.0.1:7447.")
@click.option("--key", required=True, help="The run's bus key (printed by the master).")
@click.option("--timeout", type=click.FloatRange(min=0, min_open=True), default=None, help="Seconds of silence before giving up.")
def host(role, scenario, connect, key, timeout) -> None:
    """Run one participant of SCENARIO in this process, joined to the master's bus."""
    from cosim.bus import open_session, scenario_id, serve

    sc = _scenario(scenario, None)
    if role == "body":
        from cosim.body_host import BodyHost

        p = BodyHost(sc)
    else:
        from body.model import load_model
        from cosim.fmu_host import FmuHost

        p = FmuHost(sc, [m.name for m in load_model(sc.body.model).muscles], forward_log=True)
    try:
        session = open_session(connect=connect)
    except BaseException:
        p.close()
        raise
    try:
        serve(p, session, key, timeout or sc.bus.timeout_s, identity=scenario_id(sc))
    finally:
        session.close()


@cli.command()
@click.argument("scenario", type=click.Path(dir_okay=False))
@click.option("--out", type=click.Path(file_okay=False), required=True, help="Output folder.")
@click.option("--listen", required=True, help="Zenoh endpoint the workers connect to, e.g. tcp/127.0.0.1:7447.")
@click.option("--key", required=True, help="The run's bus key.")
@click.option("--workers", type=click.IntRange(min=1), default=1, help="Workers to wait for.")
@click.option("--seed", type=click.IntRange(min=0), default=None)
@click.option("--resume", is_flag=True, help="Continue from OUT's last checkpoint.")
@click.option("--no-progress", is_flag=True)
def learner(scenario, out, listen, key, workers, seed, resume, no_progress) -> None:
    """Run the learner of a learning SCENARIO (its own process; it never imports the physics)."""
    from cosim.learner_proc import main_learner

    sc = _scenario(scenario, seed, physics=False)
    sc.learning_spec("for the learner")
    main_learner(sc, Path(out), listen, key, workers, resume, progress=not no_progress)


@cli.command()
@click.argument("scenario", type=click.Path(dir_okay=False))
@click.option("--connect", required=True, help="The learner's zenoh endpoint.")
@click.option("--key", required=True, help="The run's bus key.")
@click.option("--id", "worker_id", required=True, help="This worker's name on the bus.")
@click.option("--timeout", type=click.FloatRange(min=0, min_open=True), default=None, help="Seconds of silence before giving up.")
def worker(scenario, connect, key, worker_id, timeout) -> None:
    """Serve trials of a learning SCENARIO to its learner."""
    from cosim.bus import open_session, scenario_id, serve
    from cosim.worker import Worker

    sc = _scenario(scenario, None)
    sc.learning_spec("for a worker")
    w = Worker(sc, worker_id)
    try:
        session = open_session(connect=connect)
    except BaseException:
        w.close()
        raise
    try:
        serve(w, session, key, timeout or max(sc.bus.timeout_s, sc.learning.trial_timeout_s),
              identity=scenario_id(sc))
    finally:
        session.close()


@cli.group()
def fmus() -> None:
    """The FMUs: build them from their C sources; check one of your own."""


@fmus.command("build")
@click.option("--out", type=click.Path(file_okay=False), default=None, help="Folder for the .fmu files (default: the cache).")
def fmus_build(out) -> None:
    """Compile every FMU (FMI 2.0 and 3.0) and print the path of each .fmu written."""
    import fmus as fmus_pkg

    for p in fmus_pkg.build(Path(out) if out else None):
        click.echo(str(p))


@fmus.command("check")
@click.argument("fmu_file", type=click.Path(dir_okay=False))
@click.option("--json", "json_out", type=click.Path(dir_okay=False), default=None, help="Also write the report as JSON.")
def fmus_check(fmu_file, json_out) -> None:
    """Validate an FMU, list its variables, step it once, and say where it fits in the muscle chain."""
    from common.files import atomic_write_json
    from cosim.fmu_check import check, report

    r = check(fmu_file)
    click.echo(report(r))
    if json_out:
        atomic_write_json(json_out, r)


@cli.command()
@click.argument("run_dir", type=click.Path())
@click.option("--method", type=click.Choice(["nmf", "fa"]), default="nmf", show_default=True,
              help="NMF on the +/- split weights, or factor analysis (varimax; its basis: the mean pattern and the factors).")
@click.option("--criterion", type=click.Choice(CRITERIA), default=None,
              help="What picks k (default: vaf for nmf, parallel for fa's factors); every count is reported.")
@click.option("--out", "out", type=click.Path(file_okay=False), default=None, help="Output folder (default: RUN_DIR).")
@click.option("--k", "k", type=click.IntRange(min=1), default=None, help="Synergies in the basis (overrides the criterion).")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True, help="Seed of the shuffles and fits.")
@click.option("--seeds-of", "seeds_of", type=click.Path(dir_okay=False), default=None,
              help="The run's scenario: factor the seed co-activations the run started from with its store, as "
                   "cosim experiment does (its default basis, store+seeds).")
def synergies(run_dir, method, criterion, out, k, seed, seeds_of) -> None:
    """Synergies of RUN_DIR's final SAR store: synergies.json (the basis phase 2 drives; k by Kaiser's
    criterion, parallel analysis and the NMF VAF curve), two PNGs and synergies.rrd."""
    from cosim.analysis import read_summary, run_synergies, synergies_line

    seeds = None
    if seeds_of is not None:  # the seeds as the run built them: its scenario at the run's own seed
        from cosim.learning_setup import LearningSetup

        summary = read_summary(Path(run_dir), require=("seed", "muscles"))
        setup = LearningSetup.from_scenario(_scenario(seeds_of, int(summary["seed"]), physics=False))
        if setup.names != summary["muscles"]:
            raise InputError(seeds_of, "body", f"expected the scenario of {run_dir} (its muscles: {len(summary['muscles'])})")
        seeds = setup.played_seeds()
    r = run_synergies(run_dir, method, out, seed=seed, k=k, criterion=criterion, seeds=seeds)
    click.echo(f"{synergies_line(r)} -> {Path(r['out']) / 'synergies.json'}")


@cli.command()
@click.argument("scenario", type=click.Path(dir_okay=False))
@click.option("--out", "out", type=click.Path(file_okay=False), required=True, help="Output folder.")
@click.option("--runs", type=click.IntRange(min=1), default=4, show_default=True, help="Runs per phase.")
@click.option("--seed", type=click.IntRange(min=0), default=None, help="First run's seed (default: the scenario's).")
@click.option("--workers", type=click.IntRange(min=1, max=64), default=None, help="Local trial workers (default: the scenario's).")
@click.option("--resume", is_flag=True, help="Skip completed runs, continue an unfinished one from its checkpoint.")
@click.option("--presentations", type=click.IntRange(min=1), default=None, help="Phase-1 presentations (default: the scenario's).")
@click.option("--phase2-presentations", type=click.IntRange(min=1), default=None, help="Phase-2 presentations (default: phase 1's).")
@click.option("--listen", default=None, help="Zenoh endpoint for the workers (default: the scenario's bus.endpoint); "
              "e.g. tcp/0.0.0.0:7447 for workers on other machines.")
@click.option("--key", default=None, help="Bus key (default: generated and printed).")
@click.option("--criterion", type=click.Choice(CRITERIA), default=None,
              help="What picks each phase-1 run's k for phase 2 (default: the scenario's learning.synergy_criterion, else "
              "Kaiser's count, the paper's reading. From the hand-designed seeds Kaiser's basis is the larger and phase 2 "
              "plays better over it (torso, 4 runs: stage-6 strike+touch 87 ± 6 % against vaf's 80 ± 9 %); from the "
              "tuned seeds of reach_learning.yaml vaf's is the larger (k 8-11 against 7-8) and phase 2 ends at 88 % "
              "over it against 82 %; replay, the smallest basis that replays the store and the seeds at VAF 0.97, "
              "gave 84 % there).")
@click.option("--basis", type=click.Choice(["store", "store+seeds"]), default="store+seeds", show_default=True,
              help="What each phase-1 run's synergies are factored from: its final store (the paper), or the store "
              "and the seeds the run started from (the basis then also expresses phase 2's seeds; torso, 4 runs: "
              "phase 2 reaches phase 1's final in <= 573 of 1000 presentations, against one run at 656 over 'store').")
@click.option("--k", "k", type=click.IntRange(min=1), default=None,
              help="Synergies in every phase-1 run's basis (overrides the criterion); the number of motors makes it "
                   "full rank, the null for phase 2's 'faster and better'.")
@click.option("--null", is_flag=True,
              help="Also play each seed's phase 2 over a full-rank basis (as many synergies as muscles: no reduction), "
                   "the control for phase 2's 'faster and better', in DIR/null/ (one more run per seed; with --resume "
                   "it is added to a finished experiment).")
@click.option("--parallel", type=click.IntRange(min=1), default=None,
              help="Seeds played at once (default 2) on the shared workers (each its phase 1, synergies, phase 2): one run's "
              "pauses are filled by the other's trials. The runs' results do not depend on it.")
@click.option("--no-progress", is_flag=True, help="No progress bar.")
def experiment(scenario, out, runs, seed, workers, resume, presentations, phase2_presentations, listen, key,
               criterion, basis, k, null, parallel, no_progress) -> None:
    """The paper's protocol: RUNS phase-1 runs of a learning SCENARIO on seeds S.., the synergies of each, RUNS
    phase-2 runs over them; figure 8 of each phase (mean ± s.d.), learning curves, experiment.json, report.md."""
    from cosim.experiment import PARALLEL, phases, run_experiment

    sc = _scenario(scenario, None)  # checked whole (the workers' view); the runs need its schema only
    sc.learning_spec("for an experiment")
    r = run_experiment(_scenario(scenario, None, physics=False), Path(out), runs, seed=seed, workers=workers,
                       resume=resume, presentations=presentations, phase2_presentations=phase2_presentations,
                       criterion=criterion, basis=basis, k=k, null=null, listen=listen, run_key=key, progress=not no_progress,
                       parallel=parallel or PARALLEL, log=_log_beside_bars(not no_progress))
    last = {ph: r[ph]["figure8"][-1]["strike_touch"] for ph in phases(r["plan"])}
    rates = ", ".join(f"{ph} {f['mean']:.0%} ± {f['sd']:.0%}" for ph, f in last.items())
    click.echo(f"{sc.name}: {len(last)} × {runs} runs; last stage strike+touch {rates} -> {Path(out) / 'report.md'}")


@cli.command()
@click.argument("run_a", type=click.Path())
@click.argument("run_b", type=click.Path())
@click.option("--out", "out", type=click.Path(file_okay=False), default=".", show_default=True, help="Output folder.")
@click.option("--window", type=click.IntRange(min=1), default=100, show_default=True, help="Moving-average window, presentations.")
def compare(run_a, run_b, out, window) -> None:
    """Learning curves of RUN_A and RUN_B: compare.png and compare.json."""
    from cosim.analysis import compare_runs

    r = compare_runs(run_a, run_b, out, window)
    na, nb = r["a"]["presentations_to_target"], r["b"]["presentations_to_target"]
    click.echo(f"strike+touch final A {r['a']['final_strike_touch_rate']:.3f}, B {r['b']['final_strike_touch_rate']:.3f}; "
               f"presentations to reach A's final rate: A {na}, B {nb if nb is not None else 'never'} -> {Path(out) / 'compare.json'}")


def _echo_target(t: dict) -> None:
    """A ceiling target's line as it is done (the ceiling and design-seeds)."""
    click.echo(f"target {t['index']}: best {t['best']['reward']:.1f} ({t['best']['outcome']})", err=True)


@cli.command("ceiling")
@click.argument("scenario", type=click.Path(dir_okay=False))
@click.option("--targets", "n_targets", type=click.IntRange(min=1), required=True, help="Fixed targets drawn in the zone.")
@click.option("--budget", type=click.IntRange(min=1), default=200, show_default=True, help="CMA-ES trials per target, after its seed trials.")
@click.option("--seed", type=click.IntRange(min=0), default=None, help="Override the scenario's seed (targets, seeds, CMA-ES, mutants).")
@click.option("--out", "out", type=click.Path(file_okay=False), default=None, help="Output folder (default: runs/ceiling/<scenario name>).")
@click.option("--workers", type=click.IntRange(min=1, max=64), default=1, show_default=True, help="Processes playing a population's trials.")
@click.option("--mutants", type=click.IntRange(min=0), default=20, show_default=True, help="Mutants of each best action played.")
def ceiling_cmd(scenario, n_targets, budget, seed, out, workers, mutants) -> None:
    """Optimise the action at N fixed targets with CMA-ES under the learner's reward: ceiling.json and a table."""
    from cosim.ceiling import ceiling, table, write

    sc = _scenario(scenario, seed)
    r = ceiling(sc, n_targets, budget, workers=workers, n_mutants=mutants,
                on_target=_echo_target)
    click.echo(table(r))
    click.echo(f"-> {write(r, out or Path('runs/ceiling') / sc.name)}")


@cli.command("design-seeds")
@click.argument("scenario", type=click.Path(dir_okay=False))
@click.option("--targets", "n_targets", type=click.IntRange(min=1), default=10, show_default=True, help="Seeds to design, one per target drawn in the zone.")
@click.option("--budget", type=click.IntRange(min=1), default=200, show_default=True, help="CMA-ES trials per target, after its seed trials.")
@click.option("--seed", type=click.IntRange(min=0), default=None, help="Override the scenario's seed (the targets, CMA-ES).")
@click.option("--out", "out", type=click.Path(dir_okay=False), required=True, help="The seed file to write (YAML).")
@click.option("--sigma0", type=click.FloatRange(min=0, max=1, min_open=True), default=0.1, show_default=True,
              help="CMA-ES step size, a fraction of every entry's range: how far a seed may move from its start.")
@click.option("--workers", type=click.IntRange(min=1, max=64), default=1, show_default=True, help="Processes playing a population's trials.")
def design_seeds_cmd(scenario, n_targets, budget, seed, out, sigma0, workers) -> None:
    """Tune one designed seed per target by CMA-ES from the scenario's seeds, the idle arm held: a seed file."""
    from common.files import atomic_write_json
    from cosim.ceiling import table
    from cosim.seed_design import design_seeds, write_seeds

    sc = _scenario(scenario, seed)
    templates, r = design_seeds(sc, n_targets, budget, workers=workers, sigma0=sigma0,
                                on_target=_echo_target)
    click.echo(table(r))
    command = f"cosim design-seeds {Path(scenario).name} --targets {n_targets} --budget {budget} --seed {r['seed']} --sigma0 {sigma0:g}"
    beside = Path(out).with_suffix(".ceiling.json")  # the whole optimisation, as `cosim ceiling` writes it
    atomic_write_json(beside, r)
    click.echo(f"-> {write_seeds(templates, r, out, command)} (and {beside})")


_got_sigterm = False


def _on_sigterm(signum, frame):
    global _got_sigterm
    _got_sigterm = True
    raise Terminated()


def main() -> None:
    import signal

    signal.signal(signal.SIGTERM, _on_sigterm)
    # Ctrl-C stops a run cleanly (exit 130) even when started in the background of a script, where
    # the shell hands it SIGINT ignored (Python then never installs its handler)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        cli.main(standalone_mode=False)
        _exit(0)
    except InputError as e:
        _fail(str(e), 2)
    except click.exceptions.Exit as e:
        _exit(e.exit_code)
    except click.ClickException as e:
        _fail(e.format_message(), 2)
    except click.exceptions.Abort:  # click turns Ctrl-C (and our Terminated) into Abort
        _fail("terminated (SIGTERM)", 143) if _got_sigterm else _fail("interrupted (SIGINT)", 130)
    except RunError as e:
        _fail(str(e), 1)
    except Terminated:
        _fail("terminated (SIGTERM)", 143)
    except KeyboardInterrupt:
        _fail("interrupted (SIGINT)", 130)
    except Exception as e:  # an FMUError, a build error: still one line
        from fmus import FMUError

        if isinstance(e, FMUError) or type(e).__name__ == "BuildError":
            _fail(str(e), 1)
        raise
