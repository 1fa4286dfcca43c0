"""The `cosim` command line. Input errors: one line, exit 2. Run faults: one line, exit 1."""

from __future__ import annotations

import os

# One BLAS thread per process unless the user sets one: the learner's algebra is small and a
# second OpenBLAS thread spins between calls. Set before numpy loads; the workers inherit it.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import sys  # noqa: E402

import click  # noqa: E402

from common.errors import InputError, RunError, Terminated  # noqa: E402
from cosim.cli import body, learning, runtime, studies  # noqa: E402


def _fail(msg: str, code: int) -> None:
    click.echo(f"cosim: error: {msg}", err=True)
    _exit(code)


def _exit(code: int) -> None:
    """sys.exit, except after an FMU that runs an interpreter of its own (needsExecutionTool: a
    pythonfmu one) was loaded in this process: its library's teardown after Python's own can
    corrupt the heap at exit (PythonFMU#213). Then Python's exit handlers run, the streams are
    flushed, and the process ends without finalizing the interpreter."""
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


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
def cli() -> None:
    """Co-simulation of muscle-driven robots: C FMUs, DART/pymunk bodies, a zenoh bus, rerun logs."""


#: Every command and its line in `cosim --help`.
COMMANDS = {
    runtime.run: "Run a scenario (a learning one with its learner and workers).",
    runtime.host: "Run one participant (fmu or body) joined to a master's bus.",
    runtime.scenarios: "List the shipped scenarios.",
    runtime.fmus: "Build the FMUs; check an FMU of your own.",
    learning.learner: "Run a learning scenario's learner alone.",
    learning.worker: "Serve trials to a learner.",
    studies.synergies: "Factor a learning run's store into synergies.",
    studies.experiment: "The paper's protocol: phase-1 runs, synergies, phase-2 runs.",
    studies.compare: "Compare two learning runs' curves.",
    studies.ceiling_cmd: "CMA-ES at fixed targets: the learner's yardstick.",
    studies.design_seeds_cmd: "Tune designed seeds by CMA-ES into a seed file.",
    body.body: "Check a body model (OpenSim's too) and measure its muscle paths.",
}
for _command, _line in COMMANDS.items():
    _command.short_help = _line
    cli.add_command(_command)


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
