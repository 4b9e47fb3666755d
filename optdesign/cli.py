"""The `optdesign` command: parse arguments, run one stage, map errors to exit codes."""

import argparse
import sys
from pathlib import Path

import numpy as np

from .errors import SolveFailed, UserError
from .model import GeometryError

EXIT_OK, EXIT_USER = 0, 2


def progress(desc: str):
    from tqdm import tqdm

    return lambda items: tqdm(items, desc=desc, unit="run", leave=False, disable=None)


def _load(args):
    from .problem import load_problem, parse_overrides

    return load_problem(args.problem, parse_overrides(getattr(args, "set", None)))


def _out_dir(args, problem) -> Path:
    return Path(args.output) if args.output else Path(args.results) / problem.name


def cmd_simulate(args) -> int:
    from .model import simulate
    from .problem import design_of
    from .report.kinematics import write_kinematics
    from .report.output import OutputDir

    problem = _load(args)
    check_points(args.points)
    k = simulate(design_of(problem), args.points)
    s = k.summary()
    with OutputDir(_out_dir(args, problem)) as out:
        write_kinematics(out, k, problem.name)
        out.write_json("summary.json", {"problem": problem.name, **s})
    print(
        f"{problem.name}: stroke {s['stroke_left_deg']:.3f} deg, "
        f"peak stuck/slack {s['stuck_slack_peak_um']:.1f} um -> {out.target}"
    )
    return EXIT_OK


def check_points(points: int) -> None:
    if points < 8:
        raise UserError(f"--points must be >= 8, got {points}")


def parse_values(text: str) -> np.ndarray:
    parts = text.split(":")
    try:
        start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
        if len(parts) != 3:
            raise ValueError
    except (ValueError, IndexError):
        raise UserError(f"--values {text!r}: expected START:STOP:COUNT, e.g. 1.0:2.0:21") from None
    if count < 2 or not (np.isfinite(start) and np.isfinite(stop)) or start == stop:
        raise UserError(f"--values {text!r}: need COUNT >= 2 and finite START != STOP")
    return np.linspace(start, stop, count)


def cmd_sweep(args) -> int:
    from .model.sweep import sweep
    from .problem import design_of
    from .report.output import OutputDir
    from .report.sweep import write_sweep

    problem = _load(args)
    values = parse_values(args.values)
    check_points(args.points)
    s = sweep(design_of(problem), args.param, values, args.points, progress(f"sweep {args.param}"))
    target = Path(args.output or Path(args.results) / problem.name / f"sweep-{args.param}")
    with OutputDir(target) as out:
        fit = write_sweep(out, s, problem.name)
    msg = f"{problem.name}: {len(values)} runs over {args.param}"
    if fit:
        msg += f"; stroke = {fit['K']:.3f} k_r + {fit['B']:.4f} deg (rmse {fit['rmse_deg']:.4f})"
    print(f"{msg} -> {out.target}")
    return EXIT_OK


def run_optimize(problem, target: Path, verbose: bool) -> int:
    from .design.optimize import optimize
    from .report.design_report import failure_record, write_design_outputs
    from .report.output import OutputDir

    o = optimize(problem, progress(f"{problem.name}: starts"), verbose)
    r = o.result
    if not r.success:
        with OutputDir(target) as out:
            out.write_json("failure.json", failure_record(o))
        raise SolveFailed(f"{problem.name}: {r.message} (details: {target / 'failure.json'})")
    with OutputDir(target) as out:
        write_design_outputs(out, o)
        out.remove("failure.json")
    f = o.optimum.figures()
    rb = o.robust.search
    robust = (f"robust {rb.point.peak_um:.1f} um at yield {100 * rb.point.mc.value:.2f} %"
              if rb.success else "NO robust design")
    print(
        f"{problem.name}: {r.objective['name']} = {r.objective['value']:.6g} {r.objective['unit']}; "
        f"stroke {f['stroke_deg']:.3f} deg, peak stuck/slack {f['stuck_slack_peak_um']:.1f} um "
        f"(baseline {o.baseline.figures()['stuck_slack_peak_um']:.1f}; {robust}) -> {target}"
    )
    if not rb.success:  # the nominal results stand; the robust block says why not
        raise SolveFailed(f"{problem.name}: {rb.message}")
    return EXIT_OK


def cmd_optimize(args) -> int:
    problem = _load(args)
    return run_optimize(problem, _out_dir(args, problem), args.verbose)


def cmd_run_all(args) -> int:
    """Every problem file in a folder, one after another; a bad one does not stop the rest."""
    from .problem import load_problem

    files = sorted(Path(args.folder).glob("*.yaml"))
    if not files:
        raise UserError(f"{args.folder}: no *.yaml problem files")
    worst = EXIT_OK
    for path in files:
        try:
            problem = load_problem(path)
            root = Path(args.results) / problem.name
            code = run_optimize(problem, root, args.verbose)
            for which in problem.cam.designs:
                code = max(code, run_cam_stage(problem, which, "transcription", root / f"cam-{which}",
                                               args.verbose, where=str(path)))
        except (UserError, SolveFailed, GeometryError) as exc:
            print(f"optdesign: error: {exc}", file=sys.stderr)
            code = getattr(exc, "exit_code", EXIT_USER)
        worst = max(worst, code)
    return worst


def cmd_yield(args) -> int:
    from .design.robust import design_for
    from .design.yield_ import yield_study
    from .report.output import OutputDir
    from .report.robust_report import write_yield

    problem = _load(args)
    if args.samples is not None and args.samples < 100:
        raise UserError(f"--samples must be >= 100, got {args.samples}")
    design = design_for(problem, args.design, progress(f"{problem.name}: starts"), args.verbose)
    study = yield_study(problem, design, args.design, args.samples, progress(f"{problem.name}: Monte Carlo"))
    target = Path(args.output) if args.output else Path(args.results) / problem.name / f"yield-{args.design}"
    with OutputDir(target) as out:
        rec = write_yield(out, problem, study)
    lo, hi = rec["interval_95"]
    print(f"{problem.name} ({args.design}): yield {100 * rec['yield']:.2f} % [{100 * lo:.2f}, {100 * hi:.2f}] "
          f"of {rec['samples']} builds, limited by {rec['limiting']['name']}; most influential: "
          f"{', '.join(rec['most_influential'])} -> {target}")
    return EXIT_OK


def run_cam_stage(problem, which: str, method: str, target: Path, verbose=False, nodes=None,
                  point_bearing=False, waveform=None, where: str = "") -> int:
    from .cam.run import cam_spec, run_cam
    from .cam.waveform import load_waveform
    from .design.robust import design_for
    from .report.cam_report import write_cam
    from .report.output import OutputDir

    wave = load_waveform(waveform) if waveform else None
    design = design_for(problem, which, progress(f"{problem.name}: starts"), verbose)
    spec = cam_spec(problem, design, nodes, point_bearing, wave, where)
    o = run_cam(problem, design, spec, verbose)
    with OutputDir(target) as out:
        rec = write_cam(out, o, method, which, f"{problem.name} ({which})")
    p = rec["stuck_slack_peak_um"]
    print(
        f"{problem.name} cam ({which}, {method}): peak stuck/slack circle {p['circle']:.1f}, "
        f"march {p['march']:.1f}, transcription {p['transcription']:.1f} um; "
        f"stroke {rec['stroke_deg']['circle']:.2f} -> {rec['stroke_deg']['cam']:.2f} deg -> {target}"
    )
    return EXIT_OK


def cmd_cam(args) -> int:
    problem = _load(args)
    target = Path(args.output) if args.output else Path(args.results) / problem.name / f"cam-{args.design}"
    return run_cam_stage(problem, args.design, args.method, target, args.verbose, args.nodes,
                         args.point_bearing, args.waveform, str(args.problem))


def cmd_schema(args) -> int:
    import json

    from .problem.schema import Problem

    print(json.dumps(Problem.model_json_schema(), indent=2))
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    from .model.sweep import SWEEP_PARAMS

    parser = argparse.ArgumentParser(prog="optdesign", description=__doc__)
    parser.add_argument("-v", "--verbose", action="store_true", help="show solver logs")
    sub = parser.add_subparsers(dest="command", required=True)

    def common(p):
        p.add_argument("problem", help="problem YAML file")
        p.add_argument("-o", "--output", help="output folder (default: RESULTS/<name>/)")
        p.add_argument("--results", default="results", help="results root (default: results)")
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
    p.set_defaults(run=cmd_cam)

    p = common(sub.add_parser("yield", help="Monte Carlo yield of a design under the problem's tolerances"))
    p.add_argument("--design", choices=["baseline", "optimum", "robust"], default="optimum")
    p.add_argument("--samples", type=int, help="Monte Carlo samples (default: tolerances.samples)")
    p.set_defaults(run=cmd_yield)

    p = sub.add_parser("run-all", help="optimize and make cams for every problem file in a folder")
    p.add_argument("folder", help="folder of problem YAML files")
    p.add_argument("--results", default="results", help="results root (default: results)")
    p.add_argument("-v", "--verbose", action="store_true", default=argparse.SUPPRESS)
    p.set_defaults(run=cmd_run_all)

    p = sub.add_parser("schema", help="print the problem file's JSON Schema")
    p.set_defaults(run=cmd_schema)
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
        print("optdesign: interrupted; earlier results left as they were", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
