"""The `optdesign` command: parse arguments, run one stage, map errors to exit codes."""

import argparse
import sys
from pathlib import Path

import numpy as np

from . import limits
from .errors import SolveFailed, UserError
from .model import GeometryError

EXIT_OK, EXIT_USER = 0, 2


def _load(args):
    from .problem import load_problem, parse_overrides

    return load_problem(args.problem, parse_overrides(getattr(args, "set", None)))


def _out_dir(args, problem, default_sub: str = "") -> Path:
    if args.output == "":
        raise UserError("-o: empty path; name an output folder")
    if args.output is not None:
        return Path(args.output)
    return Path(args.results) / problem.name / default_sub


def cmd_simulate(args) -> int:
    from . import pipeline
    from .report.output import OutputDir, keep_all_but
    from .report.stages import write_simulate

    problem = _load(args)
    limits.SIMULATE_POINTS.check(args.points, "--points")
    with OutputDir(_out_dir(args, problem), keep=keep_all_but(*pipeline.SIMULATE_FILES)) as out:
        line = write_simulate(out, problem, pipeline.simulate(problem, points=args.points))
    print(line)
    return EXIT_OK


def parse_values(text: str, option: str = "--values") -> np.ndarray:
    parts = text.split(":")
    try:
        start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
        if len(parts) != 3:
            raise ValueError
    except (ValueError, IndexError):
        raise UserError(f"{option} {text!r}: expected START:STOP:COUNT, e.g. 1.0:2.0:21") from None
    if not (np.isfinite(start) and np.isfinite(stop)) or start == stop:
        raise UserError(f"{option} {text!r}: need finite START != STOP")
    limits.SWEEP_COUNT.check(count, f"{option} {text!r}: COUNT")
    return np.linspace(start, stop, count)


def cmd_sweep(args) -> int:
    from . import pipeline
    from .report.output import OutputDir
    from .report.stages import write_sweep_result

    problem = _load(args)
    values = parse_values(args.values)
    limits.SWEEP_POINTS.check(args.points, "--points")
    with OutputDir(_out_dir(args, problem, f"sweep-{args.param}"), owns=pipeline.OWNS["sweep"]) as out:
        s = pipeline.sweep(problem, args.param, values, args.points, pipeline.tqdm_progress(f"sweep {args.param}"))
        line = write_sweep_result(out, problem, s)
    print(line)
    return EXIT_OK


def cmd_optimize(args) -> int:
    from . import pipeline
    from .report.output import OutputDir, keep_matching
    from .report.stages import write_optimize

    problem = _load(args)
    with OutputDir(_out_dir(args, problem), keep=keep_matching(*pipeline.OPTIMIZE_KEEPS),
                   owns=pipeline.OWNS["optimize"]) as out:
        o = pipeline.optimize(problem, pipeline.tqdm_progress(f"{problem.name}: starts"), args.verbose)
        line = write_optimize(out, o)
    print(line)
    return EXIT_OK


def cmd_run_all(args) -> int:
    """Every problem file in a folder, one after another; a bad one does not stop the rest."""
    from . import pipeline

    worst = EXIT_OK
    for _path, exc in pipeline.run_all(args.folder, args.results, args.verbose, pipeline.tqdm_progress):
        if exc is not None:
            print(f"optdesign: error: {exc}", file=sys.stderr)
            worst = max(worst, getattr(exc, "exit_code", EXIT_USER))
    return worst


def cmd_cam(args) -> int:
    from . import pipeline
    from .cam.waveform import load_waveform
    from .report.output import OutputDir
    from .report.stages import write_cam_result

    problem = _load(args)
    check_waveform_tolerance(args.waveform_tolerance)
    if args.nodes is not None:
        limits.CAM_NODES.check(args.nodes, "--nodes")
    wave = load_waveform(args.waveform) if args.waveform else None
    with OutputDir(_out_dir(args, problem, f"cam-{args.design}"), owns=pipeline.OWNS["cam"]) as out:
        r = pipeline.synthesise_cam(problem, args.design, method=args.method, nodes=args.nodes,
                                    point_bearing=args.point_bearing, waveform=wave, verbose=args.verbose,
                                    where=str(args.problem), waveform_tolerance=args.waveform_tolerance,
                                    progress=pipeline.tqdm_progress(f"{problem.name}: starts"))
        line = write_cam_result(out, r)
    print(line)
    r.outcome.check_waveform(problem.name)  # written (summary and cam.pdf say by how much), then exit 3
    return EXIT_OK


def cmd_animate(args) -> int:
    """mechanism.gif of one design, circle or cam rollers (issue 9)."""
    from . import pipeline
    from .report.animate import animation_frames, write_animation
    from .report.output import OutputDir

    problem = _load(args)
    target = _out_dir(args, problem, f"animation-{args.design}-{args.roller}")
    with OutputDir(target, owns=pipeline.OWNS["animate"]) as out:  # the path is checked before any work
        design = pipeline.design_for(problem, args.design, progress=pipeline.tqdm_progress(f"{problem.name}: starts"),
                                     verbose=args.verbose)
        frames = animation_frames(problem, design, args.roller, args.verbose)
        n = write_animation(out.path("mechanism.gif"), frames, f"{problem.name} ({args.design})")
    print(f"{problem.name}: {n} frames, {args.roller} rollers ({args.design}) -> {target / 'mechanism.gif'}")
    return EXIT_OK


def add_waveform_tolerance(p) -> None:
    p.add_argument("--waveform-tolerance", type=float, metavar="DEG",
                   help="largest peak tracking error of --waveform [deg] (default: cam.waveform_tolerance_deg, 1)")


def check_waveform_tolerance(value):
    from .problem.schema import WAVEFORM_TOLERANCE_MAX_DEG as top

    if value is not None and not 0 < value <= top:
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
    from .report.output import OutputDir
    from .report.stages import write_loads_result

    problem = _load(args)
    if args.frequency is not None and args.frequency <= 0:
        raise UserError(f"--frequency: must be > 0 Hz, got {args.frequency:g}")
    if args.voltage is not None and args.voltage <= 0:
        raise UserError(f"--voltage: must be > 0 V, got {args.voltage:g}")
    sweep = parse_values(args.sweep_frequency, "--sweep-frequency") if args.sweep_frequency else None
    if sweep is not None and (sweep.min() <= 0 or args.voltage is not None):
        raise UserError("--sweep-frequency: frequencies must be > 0 Hz, and it sets the frequency (no --voltage)")
    sub = f"loads-{args.design}-{args.roller}" + ("-sweep" if sweep is not None else "")
    with OutputDir(_out_dir(args, problem, sub), owns=pipeline.OWNS["loads"]) as out:  # checked before any work
        r = pipeline.loads(problem, args.design, args.roller, frequency=args.frequency, voltage=args.voltage,
                           sweep=sweep, verbose=args.verbose, where=str(args.problem),
                           progress=pipeline.tqdm_progress(f"{problem.name}: loads"))
        line = write_loads_result(out, r)
    print(line)
    return EXIT_OK


def cmd_yield(args) -> int:
    from . import pipeline
    from .report.output import OutputDir
    from .report.stages import write_yield_result

    problem = _load(args)
    if args.samples is not None:
        limits.YIELD_SAMPLES.check(args.samples, "--samples")
    with OutputDir(_out_dir(args, problem, f"yield-{args.design}"), owns=pipeline.OWNS["yield"]) as out:
        study = pipeline.yield_of(problem, args.design, args.samples, progress=pipeline.tqdm_progress(problem.name),
                                  verbose=args.verbose)
        line = write_yield_result(out, problem, study)
    print(line)
    return EXIT_OK


def cmd_schema(args) -> int:
    import json

    from .problem.schema import Problem

    print(json.dumps(Problem.model_json_schema(), indent=2))
    return EXIT_OK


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
    from .model.sweep import SWEEP_PARAMS

    parser = Parser(prog="optdesign", description=__doc__)
    parser.add_argument("-v", "--verbose", action="store_true", help="show solver logs")
    sub = parser.add_subparsers(dest="command", required=True)

    def common(p):
        p.add_argument("problem", help="problem YAML file")
        p.add_argument("-o", "--output", help="output folder (default: RESULTS/<name>/)")
        p.add_argument("--results", default="results", type=results_root,
                       help="results root (default: results)")
        p.add_argument("-v", "--verbose", action="store_true", default=argparse.SUPPRESS)
        p.add_argument(
            "--set", action="append", metavar="NAME=VALUE", help="override a design field"
        )
        return p

    p = common(sub.add_parser("simulate", help="kinematics of the problem's design"))
    p.add_argument("--points", type=int, default=3600, help="crank angles (default 3600)")
    p.set_defaults(run=cmd_simulate)

    p = common(sub.add_parser("sweep", help="stroke and trajectory against one parameter"))
    p.add_argument("--param", required=True, choices=SWEEP_PARAMS)
    p.add_argument("--values", required=True, metavar="START:STOP:COUNT")
    p.add_argument("--points", type=int, default=720, help="crank angles per run (default 720)")
    p.set_defaults(run=cmd_sweep)

    p = common(sub.add_parser("optimize", help="design search, robustness and report"))
    p.set_defaults(run=cmd_optimize)

    p = common(sub.add_parser("cam", help="cam roller profile: transcription NLP, with the article's march as baseline"))
    p.add_argument("--design", choices=["baseline", "optimum", "robust"], default="baseline")
    p.add_argument("--method", choices=["transcription", "march"], default="transcription",
                   help="whose profile is exported (both are always judged)")
    p.add_argument("--point-bearing", action="store_true", help="bearing as a point (the article's simplification)")
    p.add_argument("--waveform", metavar="FILE.csv", help="prescribed left flapping angle: alpha_deg,flap_deg")
    p.add_argument("--nodes", type=int, help="crank nodes of the transcription (default: problem's cam.nodes)")
    add_waveform_tolerance(p)
    p.set_defaults(run=cmd_cam)

    p = common(sub.add_parser("loads", help="string tension, crank torque and motor current over a periodic turn"))
    p.add_argument("--design", choices=["baseline", "optimum", "robust"], default="baseline")
    p.add_argument("--roller", choices=["circle", "cam"], default="circle",
                   help="cam: the transcription cam that `optdesign cam` designs for the design")
    drive = p.add_mutually_exclusive_group()
    drive.add_argument("--frequency", type=float, metavar="HZ", help="set crank frequency")
    drive.add_argument("--voltage", type=float, metavar="V", help="set motor voltage (crank speed is an output)")
    drive.add_argument("--sweep-frequency", metavar="A:B:N", help="a frequency sweep: sweep.csv and sweep.pdf")
    p.set_defaults(run=cmd_loads)

    p = common(sub.add_parser("yield", help="Monte Carlo yield of a design under the problem's tolerances"))
    p.add_argument("--design", choices=["baseline", "optimum", "robust"], default="optimum")
    p.add_argument("--samples", type=int, help="Monte Carlo samples (default: tolerances.samples)")
    p.set_defaults(run=cmd_yield)

    p = sub.add_parser("run-all", help="optimize and make cams for every problem file in a folder")
    p.add_argument("folder", help="folder of problem YAML files")
    p.add_argument("--results", default="results", type=results_root,
                       help="results root (default: results)")
    p.add_argument("-v", "--verbose", action="store_true", default=argparse.SUPPRESS)
    p.set_defaults(run=cmd_run_all)

    p = sub.add_parser("schema", help="print the problem file's JSON Schema")
    p.set_defaults(run=cmd_schema)
    add_animate(sub, common)
    add_version(parser)
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.run(args)
    except (UserError, SolveFailed) as exc:
        print(f"optdesign: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except GeometryError as exc:
        where = f"{args.problem}: " if getattr(args, "problem", None) else ""
        print(f"optdesign: error: {where}{exc}", file=sys.stderr)
        return EXIT_USER
    except KeyboardInterrupt:
        print("optdesign: interrupted; no partial results written", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
