"""The `optdesign` command: parse arguments, run one stage, map errors to exit codes."""

import argparse
import re
import signal
import sys
from contextlib import contextmanager
from pathlib import Path

from . import limits
from .errors import SolveFailed, UserError

EXIT_OK, EXIT_USER, EXIT_INTERRUPTED = 0, 2, 130


def _overrides(args) -> dict:
    from .problem import parse_overrides

    return parse_overrides(getattr(args, "set", None))


def _load(args):
    from .problem import load_problem

    return load_problem(args.problem, _overrides(args))


def _out_dir(args, problem, default_sub: str = "") -> Path:
    if args.output == "":
        raise UserError("-o: empty path; name an output folder")
    if args.output is not None:
        return Path(args.output)
    return Path(args.results) / problem.name / default_sub


def _folder(args, problem, command: str, **choices) -> Path:
    from .pipeline import default_folder

    return _out_dir(args, problem, default_folder(command, **choices))


@contextmanager
def _results(command: str, target: Path, problem):
    """The command's output folder (its row of pipeline/outputs.py), checked
    before any work; exit 3 leaves failure.json."""
    from .pipeline import failing_with_record, results_folder

    with results_folder(command, target, problem.name) as out, failing_with_record(out, problem.name, command):
        yield out


def cmd_simulate(args) -> int:
    from . import pipeline
    from .report.stages import write_simulate

    problem = _load(args)
    limits.SIMULATE_POINTS.check(args.points, "--points")
    with _results("simulate", _folder(args, problem, "simulate"), problem) as out:
        line = write_simulate(out, problem, pipeline.simulate(problem, points=args.points))
    print(line)
    return EXIT_OK


def parse_values(text: str, option: str = "--values", limit: limits.Limit | None = None):
    """START:STOP:COUNT as an array, each end finite (and within ``limit``)."""
    import numpy as np

    parts = text.split(":")
    try:
        start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
        if len(parts) != 3:
            raise ValueError
    except (ValueError, IndexError):
        raise UserError(f"{option} {text!r}: expected START:STOP:COUNT, e.g. 1.0:2.0:21") from None
    if not (np.isfinite(start) and np.isfinite(stop)) or start == stop:
        raise UserError(f"{option} {text!r}: need finite START != STOP")
    if limit is not None:
        limit.check(start, f"{option} {text!r}: START")
        limit.check(stop, f"{option} {text!r}: STOP")
    limits.SWEEP_COUNT.check(count, f"{option} {text!r}: COUNT")
    return np.linspace(start, stop, count)


def cmd_sweep(args) -> int:
    from . import pipeline
    from .report.stages import write_sweep_result

    problem = _load(args)
    if args.param in _overrides(args):
        raise UserError(f"--set {args.param}: the sweep sets {args.param} at every run (--param {args.param}); "
                        "drop one of the two")
    values = parse_values(args.values)
    limits.SWEEP_POINTS.check(args.points, "--points")
    with _results("sweep", _folder(args, problem, "sweep", param=args.param), problem) as out:
        line = write_sweep_result(out, problem, pipeline.sweep(problem, args.param, values, args.points))
    print(line)
    return EXIT_OK


def cmd_optimize(args) -> int:
    from . import pipeline
    from .report.stages import write_optimize

    problem = _load(args)
    with _results("optimize", _folder(args, problem, "optimize"), problem) as out:
        study = pipeline.Study(problem)
        line = write_optimize(out, study.outcome, study.figures)
    print(line)
    return EXIT_OK


def cmd_run_all(args) -> int:
    """Every problem file in a folder (-j at once); a bad one does not stop the rest."""
    from . import pipeline

    steps = pipeline.steps_named(args.stages)  # an unknown stage: exit 2 before any work
    worst = EXIT_OK
    for _path, exc in pipeline.run_all(args.folder, args.results, jobs=args.jobs, stages=[s.name for s in steps]):
        if exc is not None:
            print(f"optdesign: error: {_relaxing(exc) if isinstance(exc, SolveFailed) else exc}", file=sys.stderr)
            worst = max(worst, getattr(exc, "exit_code", EXIT_USER))
    return worst


def cmd_cam(args) -> int:
    from . import pipeline
    from .cam.waveform import load_waveform
    from .report.stages import write_cam_result

    problem = _load(args)
    check_waveform_tolerance(args.waveform_tolerance)
    if args.nodes is not None:
        limits.CAM_NODES.check(args.nodes, "--nodes")
        limits.check_cam_memory(args.nodes, problem.cam.harmonics, "--nodes")
    wave = load_waveform(args.waveform) if args.waveform else None
    with _results("cam", _folder(args, problem, "cam", design=args.design), problem) as out:
        r = pipeline.synthesise_cam(problem, args.design, method=args.method, nodes=args.nodes,
                                    point_bearing=args.point_bearing, waveform=wave,
                                    waveform_tolerance=args.waveform_tolerance)
        line = write_cam_result(out, r)
        try:
            r.outcome.check_waveform(problem.name)
            missed = None
        except SolveFailed as exc:  # the cam is written (summary and cam.pdf say by how much), then exit 3
            missed = out.record_failure(problem.name, "cam", str(exc), beside=True)
    print(line)
    if missed is not None:
        raise missed
    return EXIT_OK


def cmd_animate(args) -> int:
    """mechanism.gif of one design, circle or cam rollers (issue 9)."""
    from . import pipeline
    from .report.stages import write_animation_result

    problem = _load(args)
    with _results("animate", _folder(args, problem, "animate", design=args.design, roller=args.roller),
                  problem) as out:  # the path is checked before any work
        line = write_animation_result(out, pipeline.animate(problem, args.design, args.roller))
    print(line)
    return EXIT_OK


def cmd_codesign(args) -> int:
    """The robust co-design of geometry and cam (issue 13): codesign/ of the problem."""
    from . import pipeline
    from .report.stages import write_codesign_result

    problem = _load(args)
    if args.samples is not None:
        limits.CODESIGN_SAMPLES.check(args.samples, "--samples")
    with _results("codesign", _folder(args, problem, "codesign"), problem) as out:  # checked before any work
        line = write_codesign_result(out, pipeline.codesign(problem, samples=args.samples))
    print(line)
    return EXIT_OK


def add_codesign(sub, common) -> None:
    p = common(sub.add_parser("codesign", help="robust co-design of geometry and cam in one NLP, "
                                               "judged by the cam Monte Carlo"))
    p.add_argument("--samples", type=INT,
                   help=f"Monte Carlo builds that judge each route (default: robust.samples; "
                        f"{limits.CODESIGN_SAMPLES.lower} to {limits.CODESIGN_SAMPLES.upper})")
    p.set_defaults(run=cmd_codesign)


def add_waveform_tolerance(p) -> None:
    p.add_argument("--waveform-tolerance", type=FLOAT, metavar="DEG",
                   help="largest peak tracking error of --waveform [deg] (default: cam.waveform_tolerance_deg, 1)")


def check_waveform_tolerance(value):
    top = limits.WAVEFORM_TOLERANCE_MAX_DEG

    if value is not None and not 0 < value <= top:  # NaN fails this too
        raise UserError(f"--waveform-tolerance must be in (0, {top:g}] deg, got {value:g}")
    return value


def add_animate(sub, common) -> None:
    p = common(sub.add_parser("animate", help="mechanism.gif: the drive through one crank turn"))
    p.add_argument("--design", choices=["baseline", "optimum", "robust"], default="baseline")
    p.add_argument("--roller", choices=["circle", "cam"], default="circle",
                   help="circular rollers, or the transcription's cam for the design")
    p.set_defaults(run=cmd_animate)


def add_version(parser) -> None:
    from . import __version__

    parser.add_argument("--version", action="version", version=f"optdesign {__version__}")


def cmd_loads(args) -> int:
    from . import pipeline
    from .loads.run import unjudged
    from .report.stages import write_loads_result

    problem = _load(args)
    if args.frequency is not None:
        limits.LOADS_FREQUENCY.check(args.frequency, "--frequency")
    if args.voltage is not None:
        limits.LOADS_VOLTAGE.check(args.voltage, "--voltage")
    sweep = (parse_values(args.sweep_frequency, "--sweep-frequency", limits.LOADS_FREQUENCY)
             if args.sweep_frequency else None)
    folder = _folder(args, problem, "loads", design=args.design, roller=args.roller,
                     sweep="-sweep" if sweep is not None else "")
    with _results("loads", folder, problem) as out:  # checked before any work
        r = pipeline.loads(problem, args.design, args.roller, frequency=args.frequency, voltage=args.voltage,
                           sweep=sweep)
        line = write_loads_result(out, r)
        missed = unjudged(r) if sweep is not None else ""
        if missed:  # every point is written (sweep.csv's judged_ok, marked on sweep.pdf), then exit 3
            missed = out.record_failure(problem.name, "loads", missed, beside=True,
                                        frequencies_hz=[x.model.frequency for x in r if not x.judged_ok])
    print(line)
    if missed:
        raise missed
    return EXIT_OK


def cmd_yield(args) -> int:
    from . import pipeline
    from .report.stages import write_yield_result

    problem = _load(args)
    if args.samples is not None:
        limits.YIELD_SAMPLES.check(args.samples, "--samples")
    if args.keep_samples is not None:
        limits.KEEP_SAMPLES.check(args.keep_samples, "--keep-samples")
    with _results("yield", _folder(args, problem, "yield", design=args.design), problem) as out:
        study = pipeline.yield_of(problem, args.design, args.samples)
        line = write_yield_result(out, problem, study, args.keep_samples)
    print(line)
    return EXIT_OK


def cmd_schema(args) -> int:
    import json

    from .problem.schema import Problem

    print(json.dumps(Problem.model_json_schema(), indent=2))
    return EXIT_OK


def _number(kind):
    """An argparse type: ``kind`` of the text, but not Python's own forms (1_0 is not 10; issue 27 item 17)."""
    def read(text: str):
        if "_" in text:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number")
        try:
            return kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {'an integer' if kind is int else 'a number'}") from None

    return read


FLOAT, INT = _number(float), _number(int)


def results_root(text: str) -> str:
    """--results: a folder name (an empty one would write into the working folder)."""
    if text == "":
        raise argparse.ArgumentTypeError("empty path; name a results folder")
    return text


class Parser(argparse.ArgumentParser):
    """Usage errors in one line, like every other bad input (exit 2)."""

    def error(self, message):
        self.exit(EXIT_USER, f"optdesign: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    # the model's constants, not the pipeline's module: --help and a usage error answer without loading the solvers
    from .model.kinematics import DEFAULT_SIMULATE_POINTS
    from .model.sweep import DEFAULT_SWEEP_POINTS, SWEEP_PARAMS

    parser = Parser(prog="optdesign", description=__doc__)
    parser.add_argument("-v", "--verbose", action="store_true", help="show solver logs")
    sub = parser.add_subparsers(dest="command", required=True)

    def common(p):
        p.add_argument("problem", help="problem YAML file")
        where = p.add_mutually_exclusive_group()  # both given: one would be ignored
        where.add_argument("-o", "--output", help="output folder (default: RESULTS/<name>/)")
        where.add_argument("--results", default="results", type=results_root,
                           help="results root (default: results)")
        p.add_argument("-v", "--verbose", action="store_true", default=argparse.SUPPRESS)
        p.add_argument(
            "--set", action="append", metavar="NAME=VALUE", help="override a design field"
        )
        return p

    p = common(sub.add_parser("simulate", help="kinematics of the problem's design"))
    p.add_argument("--points", type=INT, default=DEFAULT_SIMULATE_POINTS,
                   help=f"crank angles (default {DEFAULT_SIMULATE_POINTS})")
    p.set_defaults(run=cmd_simulate)

    p = common(sub.add_parser("sweep", help="stroke and trajectory against one parameter"))
    p.add_argument("--param", required=True, choices=SWEEP_PARAMS)
    p.add_argument("--values", required=True, metavar="START:STOP:COUNT")
    p.add_argument("--points", type=INT, default=DEFAULT_SWEEP_POINTS,
                   help=f"crank angles per run (default {DEFAULT_SWEEP_POINTS})")
    p.set_defaults(run=cmd_sweep)

    p = common(sub.add_parser("optimize", help="design search, robustness and report"))
    p.set_defaults(run=cmd_optimize)

    p = common(sub.add_parser("cam", help="cam roller profile: transcription NLP, with the article's march as baseline"))
    p.add_argument("--design", choices=["baseline", "optimum", "robust"], default="baseline")
    p.add_argument("--method", choices=["transcription", "march"], default="transcription",
                   help="whose profile is exported (both are always judged)")
    p.add_argument("--point-bearing", action="store_true", help="bearing as a point (the article's simplification)")
    p.add_argument("--waveform", metavar="FILE.csv", help="prescribed left flapping angle: alpha_deg,flap_deg")
    p.add_argument("--nodes", type=INT, help="crank nodes of the transcription (default: problem's cam.nodes)")
    add_waveform_tolerance(p)
    p.set_defaults(run=cmd_cam)

    p = common(sub.add_parser("loads", help="string tension, crank torque and motor current over a periodic turn"))
    p.add_argument("--design", choices=["baseline", "optimum", "robust"], default="baseline")
    p.add_argument("--roller", choices=["circle", "cam"], default="circle",
                   help="cam: the transcription cam that `optdesign cam` designs for the design")
    drive = p.add_mutually_exclusive_group()
    drive.add_argument("--frequency", type=FLOAT, metavar="HZ", help="set crank frequency")
    drive.add_argument("--voltage", type=FLOAT, metavar="V", help="set motor voltage (crank speed is an output)")
    drive.add_argument("--sweep-frequency", metavar="A:B:N", help="a frequency sweep: sweep.csv and sweep.pdf")
    p.set_defaults(run=cmd_loads)

    p = common(sub.add_parser("yield", help="Monte Carlo yield of a design under the problem's tolerances"))
    p.add_argument("--design", choices=["baseline", "optimum", "robust"], default="optimum")
    p.add_argument("--samples", type=INT,
                   help=f"Monte Carlo samples (default: tolerances.samples; at most {limits.YIELD_SAMPLES.upper})")
    p.add_argument("--keep-samples", type=INT, metavar="N",
                   help="builds kept in samples.csv and yield.pdf's scatter (default 100000; all are counted)")
    p.set_defaults(run=cmd_yield)

    p = sub.add_parser("run-all", help="optimize, cams, loads and the co-design for every problem file in a folder")
    p.add_argument("folder", help="folder of problem YAML files")
    p.add_argument("--results", default="results", type=results_root,
                       help="results root (default: results)")
    p.add_argument("-v", "--verbose", action="store_true", default=argparse.SUPPRESS)
    p.add_argument("-j", "--jobs", type=INT, metavar="N",
                   help="problems at once, in worker processes (default: min(cores, problems))")
    p.add_argument("--stages", metavar="A,B,...",
                   help="run only these stages, in run-all's order (default: all: optimize,cam,loads,codesign)")
    p.set_defaults(run=cmd_run_all)

    p = sub.add_parser("schema", help="print the problem file's JSON Schema")
    p.set_defaults(run=cmd_schema)
    add_animate(sub, common)
    add_codesign(sub, common)
    add_version(parser)
    return parser


def main(argv=None) -> int:
    """The command's exit status. A Ctrl-C at any moment of it, its imports
    included, is exit 130 and one line (this module imports only light ones)."""
    noted: list[int] = []
    done = sys.modules.get("optdesign.output")  # not imported yet: its COMMITTED starts empty
    if done is not None:  # COMMITTED is what this command commits (the interrupt's line lists it), from here:
        done.COMMITTED.clear()  # an earlier command's in this process (the API, tests) are not this one's
    try:
        with _ctrl_c_noted(noted):
            return _main(argv, noted)
    except KeyboardInterrupt:
        return _interrupted()


@contextmanager
def _ctrl_c_noted(noted: list):
    """From main's first line, each SIGINT is noted, then raised. Before the
    command's own guard (interrupts_noted) its imports run, and a library may
    catch the KeyboardInterrupt there: CasADi's module-level ``try: import
    threading ... except:`` did, and the command then ran to the end and
    exited 0. Noted, it stops the command before it runs."""
    def note(signum, frame):
        noted.append(signum)
        raise KeyboardInterrupt

    try:
        previous = signal.signal(signal.SIGINT, note)
    except ValueError:  # not the main thread: the signal goes to the main thread's handler
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def run() -> None:
    """The console script: main, then a Ctrl-C while the interpreter shuts down (its
    atexit handlers) is ignored: the result's line and files are out already."""
    try:
        code = main()
    except KeyboardInterrupt:
        code = EXIT_INTERRUPTED
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    sys.exit(code)


def _main(argv, noted: list) -> int:
    """``noted``: the SIGINTs since main began (see _ctrl_c_noted)."""
    from .model import GeometryError
    from .options import Options, using
    from .output import INTERRUPTS, caused_by_interrupt, interrupts_noted

    args = build_parser().parse_args(argv)
    if noted:  # a Ctrl-C during the imports above that a library caught: the command does not run
        return _interrupted()
    try:
        with using(Options(verbose=args.verbose, progress=True)), interrupts_noted(), _quiet(args.verbose):
            code = args.run(args)
        return _interrupted() if INTERRUPTS or noted else code  # a Ctrl-C some library caught
    except (UserError, SolveFailed, GeometryError) as exc:
        text = _named(args, exc)
        print(f"optdesign: error: {_relaxing(text) if isinstance(exc, SolveFailed) else text}", file=sys.stderr)
        return getattr(exc, "exit_code", EXIT_USER)
    except KeyboardInterrupt:
        return _interrupted()
    except OSError as exc:  # the file system refused a path (too long, no space, ...): one line, what and where
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"optdesign: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return EXIT_USER
    except SystemError as exc:  # Ctrl-C inside a CasADi call made from numpy or scipy
        if not caused_by_interrupt(exc):
            raise
        return _interrupted()


class _WithoutLibraryWarnings:
    """sys.stderr without CasADi's log lines ("CasADi - <date> WARNING(...)"): an
    exit 3 is one line (issue 27 item 14); -v shows them."""

    drops_text = True

    def __init__(self, stream):
        self.stream, self.dropping = stream, False

    def write(self, text):
        if self.dropping or text.startswith("CasADi - "):
            self.dropping = not text.endswith("\n")  # its line may come in pieces
            return len(text)
        return self.stream.write(text)

    def __getattr__(self, name):
        return getattr(self.stream, name)


@contextmanager
def _quiet(verbose: bool):
    """Library warnings (CasADi's log, Python warnings from scipy or numpy) unshown unless -v."""
    import warnings

    if verbose:
        yield
        return
    stream = sys.stderr
    sys.stderr = _WithoutLibraryWarnings(stream)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            yield
    finally:
        sys.stderr = stream


def _named(args, exc) -> str:
    """The message, with the problem file in front unless it names it already."""
    text, where = str(exc), getattr(args, "problem", None)
    head = text.split(": ", 1)[0]
    if not where or str(where) in text or text.startswith("-") or "/" in head or Path(head).exists():
        return text  # it names the file, the option or the output folder already
    return f"{where}: {text}"


def _relaxing(text) -> str:
    """A failure that names a constraint also names the settings that relax it."""
    from .design.constraints import RELAXED_BY

    text = str(text)
    # a name where a failure names a constraint ("span by 0.3", "span (Eq. 10...", "span not finite",
    # "span limits it"), not the word in prose ("the loaded strokes span 163-164 deg", "would wrap onto itself")
    named = [c for c in RELAXED_BY if re.search(rf"\b{c}(?= by | \(| not finite| limits)", text)]
    if not named or "relax it" in text:
        return text
    hints = "; ".join(f"{c}: {', '.join(RELAXED_BY[c])}" for c in named)
    head, sep, details = text.rpartition(" (details: ")
    if sep:  # the line ends with where the record is (docs/cli.md)
        return f"{head} (settings that relax it: {hints}){sep}{details}"
    return f"{text} (settings that relax it: {hints})"


def _stderr():
    """sys.stderr beneath any stream that drops text (a solve guard's quiet one, left in
    place by a Ctrl-C in its exit, would swallow the interrupt's one line)."""
    stream = sys.stderr
    while getattr(type(stream), "drops_text", False):
        stream = stream.stream
    return stream


def _interrupted() -> int:
    """One line that says what is on disk: the folders committed before the interrupt, or nothing."""
    output = sys.modules.get("optdesign.output")  # not imported yet (a Ctrl-C during the imports): nothing committed
    done = list(dict.fromkeys(str(p) for p in (output.COMMITTED if output else [])))
    if done:
        shown = ", ".join(done[:3]) + (f" and {len(done) - 3} more" if len(done) > 3 else "")
        print(f"optdesign: interrupted; committed before the interrupt, complete: {shown}; "
              "nothing partial written", file=_stderr())
    else:
        print("optdesign: interrupted; nothing written, the old results are unchanged", file=_stderr())
    return EXIT_INTERRUPTED


if __name__ == "__main__":
    run()
