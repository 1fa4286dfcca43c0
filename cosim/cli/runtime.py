"""`cosim run`, `host`, `scenarios` and `fmus`: run a scenario, host one of its participants, list
the shipped scenarios, build or check FMUs."""

from __future__ import annotations

from pathlib import Path

import click

from cosim.cli import helpers


@click.command()
@click.argument("scenario", type=click.Path(dir_okay=False))
@click.option(
    "--out",
    "out",
    type=click.Path(file_okay=False),
    default=None,
    help="Output folder (run.rrd, summary.json); default: a new runs/<scenario name>[-N].",
)
@click.option("--seed", type=click.IntRange(min=0), default=None, help="Override the scenario's seed.")
@click.option(
    "--split", default=None, help="Participants to run in their own processes over zenoh: fmu,body."
)
@click.option("--external", default=None, help="Participants started by hand with `cosim host` (waited for).")
@click.option("--key", default=None, help="Bus key for this run (needed with --external).")
@click.option(
    "--workers", type=click.IntRange(min=1, max=64), default=None, help="Trial workers (learning scenarios)."
)
@click.option("--resume", is_flag=True, help="Continue a learning run from OUT's last checkpoint.")
@click.option("--no-progress", is_flag=True, help="No progress bar.")
def run(scenario, out, seed, split, external, key, workers, resume, no_progress) -> None:
    """Run SCENARIO (a file or a shipped scenario's name) and write OUT/run.rrd and OUT/summary.json;
    a learning scenario runs its learner and workers and writes OUT/learning.rrd and OUT/figure8.png
    too. Without --out, OUT is a new folder runs/<scenario name>[-N], printed at the start."""
    from cosim.master import run as run_master

    if out is None and resume:
        raise click.UsageError("--resume needs --out DIR: the folder of the run to continue")
    sc = helpers.load(scenario, seed)
    if out is None:
        out = helpers.new_run_dir(sc.name)
        click.echo(f"{sc.name}: writing to {out}", err=True)
    if sc.learning is not None:
        from cosim.learning.launch import run_learning

        s = run_learning(
            sc,
            Path(out),
            workers=workers or sc.learning.workers,
            resume=resume,
            progress=not no_progress,
            seed=seed,
        )
        last = s["outcomes_by_stage"][-1]
        click.echo(
            f"{sc.name}: {s['presentations']} presentations, last stage strike {last['strike']:.0%} "
            f"touch {last['touch']:.0%} -> {Path(out) / 'summary.json'}"
        )
        return
    s = run_master(
        sc,
        Path(out),
        processes=helpers.parts(split, "--split"),
        external=helpers.parts(external, "--external") or [],
        progress=not no_progress,
        run_key=key,
        log=helpers.log_beside_bars(not no_progress),
    )
    if s["status"] == "ended_by_fmu":  # a clean end an FMU asked for: one line naming it and the time
        click.echo(f"{sc.name}: ended by {s['ended_by']['message']}", err=True)
    click.echo(
        f"{sc.name}: {s['steps']} steps, {s['sim_time_s']:.3f} s simulated in {s['wall_time_s']:.2f} s "
        f"(x{s['real_time_factor']:.1f} real time) -> {Path(out) / 'summary.json'}"
    )


@click.command()
@click.argument("role", type=click.Choice(["fmu", "body"]))
@click.argument("scenario", type=click.Path(dir_okay=False))
@click.option("--connect", required=True, help="The master's zenoh endpoint, e.g. tcp/127.0.0.1:7447.")
@click.option("--key", required=True, help="The run's bus key (printed by the master).")
@click.option(
    "--timeout",
    type=click.FloatRange(min=0, min_open=True),
    default=None,
    help="Seconds of silence before giving up (default: the scenario's bus.timeout_s).",
)
def host(role, scenario, connect, key, timeout) -> None:
    """Run one participant of SCENARIO in this process, joined to the master's bus."""
    from cosim.bus import open_session, scenario_id, serve

    sc = helpers.load(scenario, None)
    if role == "body":
        from cosim.body_host import BodyHost

        p = BodyHost(sc)
    else:
        from body import load_model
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


@click.group()
def fmus() -> None:
    """The FMUs: build them from their C sources; check one of your own."""


@fmus.command("build")
@click.option(
    "--out",
    type=click.Path(file_okay=False),
    default=None,
    help="Folder for the .fmu files (default: the cache).",
)
def fmus_build(out) -> None:
    """Compile every FMU (FMI 2.0 and 3.0) and print the path of each .fmu written."""
    import fmus as fmus_pkg

    for p in fmus_pkg.build(Path(out) if out else None):
        click.echo(str(p))


@fmus.command("check")
@click.argument("fmu_file", type=click.Path(dir_okay=False))
@click.option(
    "--json", "json_out", type=click.Path(dir_okay=False), default=None, help="Also write the report as JSON."
)
def fmus_check(fmu_file, json_out) -> None:
    """Validate an FMU, list its variables, step it once, and say where it fits in the muscle chain."""
    from common.files import atomic_write_json
    from cosim.fmu_check import check, report

    r = check(fmu_file)
    click.echo(report(r))
    if json_out:
        atomic_write_json(json_out, r)


@click.command()
def scenarios() -> None:
    """List the scenarios that ship with the platform: `cosim run NAME` runs one by its name."""
    from cosim.scenario import shipped_scenarios

    for path in shipped_scenarios():
        lines = path.read_text(encoding="utf-8").splitlines()
        title = lines[0].lstrip("# ").strip() if lines and lines[0].startswith("#") else ""
        click.echo(f"{path.stem:<30} {title}")
