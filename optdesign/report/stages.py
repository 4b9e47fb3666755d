"""Writers of the pipeline's stage results: each writes one result into an
OutputDir and returns the one line the CLI prints."""



def write_simulate(out, problem, k) -> str:
    from .kinematics import write_kinematics

    s = k.summary()
    write_kinematics(out, k, problem.name)
    out.write_json("summary.json", {"problem": problem.name, **s})
    return (f"{problem.name}: stroke {s['stroke_left_deg']:.3f} deg, "
            f"peak stuck/slack {s['stuck_slack_peak_um']:.1f} um -> {out.target}")


def write_sweep_result(out, problem, s) -> str:
    from .sweep import write_sweep

    fit = write_sweep(out, s, problem.name)
    msg = f"{problem.name}: {len(s.values)} runs over {s.param}"
    if fit:
        msg += f"; stroke = {fit['K']:.3f} k_r + {fit['B']:.4f} deg (rmse {fit['rmse_deg']:.4f})"
    return f"{msg} -> {out.target}"


def write_optimize(out, o, figures=None) -> str:
    """The optimize stage's files. A failed search writes only failure.json
    over the earlier results and raises SolveFailed. ``figures``: what makes
    the report's grids and Monte Carlos, called only for a success (a Study's
    ``figures``; default design.figures.design_figures of ``o``)."""
    from ..design.choices import choice_records
    from .design_report import failure_record, write_design_outputs

    r, name = o.result, o.problem.name
    if not r.success:  # the search's record: why, what is violated, the least violating design
        rec = {k: v for k, v in failure_record(o).items() if k not in ("problem", "success")}
        raise out.record_failure(name, "optimize", rec.pop("message"), say=f"{name}: {r.message}", **rec)
    rb = o.robust.search if o.robust is not None else None
    if rb is not None and not rb.success:  # no design reaches the yield: the stage failed
        raise out.record_failure(name, "robust", rb.message, say=f"{name}: {rb.message}", target_yield=rb.target,
                                 **({"choices": choice_records(o.choices)} if o.choices is not None else {}))
    if figures is None:
        from ..design.figures import design_figures

        def figures():
            return design_figures(o)

    write_design_outputs(out, o, figures())
    out.remove("failure.json")
    f = o.optimum.figures()
    robust = f"; robust {rb.point.peak_um:.1f} um at yield {100 * rb.point.mc.value:.2f} %" if rb else ""
    judged = loaded_note(f.get("loaded", ()))
    return (f"{name}: {r.objective['name']} = {r.objective['value']:.6g} {r.objective['unit']}; "
            f"stroke {f['stroke_deg']:.3f} deg{judged}, peak stuck/slack {f['stuck_slack_peak_um']:.1f} um "
            f"(baseline {o.baseline.figures()['stuck_slack_peak_um']:.1f}{robust}) -> {out.target} "
            f"(IPOPT {r.time_s:.1f} s)")


def loaded_note(rows) -> str:
    """' (loaded 159.2-160.8 deg at 5 points, solve_ivp)' of design.loaded's rows ('' for none)."""
    loaded = [p["stroke_loaded_deg"] for p in rows]
    if len(loaded) == 1:  # was 'loaded 159.245-159.245 deg at 1 points'
        return f" (loaded {loaded[0]:.3f} deg at {rows[0]['point']}, solve_ivp)"
    return f" (loaded {min(loaded):.3f}-{max(loaded):.3f} deg at {len(loaded)} points, solve_ivp)" if loaded else ""


def write_yield_result(out, problem, study, keep: int | None = None) -> str:
    """yield.json, samples.csv (its first ``keep`` builds) and yield.pdf."""
    from .robust_report import write_yield

    rec = write_yield(out, problem, study, keep)
    lo, hi = rec["interval_95"]
    return (f"{problem.name} ({study.which}): yield {100 * rec['yield']:.2f} % [{100 * lo:.2f}, {100 * hi:.2f}] "
            f"of {rec['samples']} builds, {limited_by(problem, rec)} -> {out.target}")


def limited_by(problem, rec) -> str:
    """What limits the yield, or why nothing does (zero tolerances, no failing build)."""
    t = problem.tolerances
    if all(getattr(t, n) == 0 for n in ("r0", "r1", "r3", "d", "L")):
        return "every tolerance is zero, so every build is the drawing (nothing limits it)"
    if rec["yield"] >= 1:
        return "no build fails (nothing limits it)"
    return f"limited by {rec['limiting']['name']}; most influential: {', '.join(rec['most_influential'])}"


def write_cam_result(out, r) -> str:
    from .cam_report import write_cam

    rec = write_cam(out, r.outcome, r.method, r.which, r.title)
    p = rec["stuck_slack_peak_um"]
    return (f"{r.problem.name} cam ({r.which}, {r.method}): peak stuck/slack circle {p['circle']:.1f}, "
            f"march {p['march']:.1f}, transcription {p['transcription']:.1f} um; "
            f"stroke {rec['stroke_deg']['circle']:.2f} -> {rec['stroke_deg']['cam']:.2f} deg"
            f"{march_warning(rec) if r.method == 'march' else ''} -> {out.target} "
            f"(IPOPT {r.outcome.solution.time_s:.1f} s)")


def write_loads_result(out, r) -> str:
    """A LoadsResult, or a frequency sweep (a list of them)."""
    from .loads_report import write_loads, write_loads_sweep

    return write_loads_sweep(out, r) if isinstance(r, list) else write_loads(out, r)


def march_warning(rec) -> str:
    """The exported march's stroke verdict, for the one line (the summary's march block)."""
    m = rec["march"]
    if m.get("holds_the_stroke", True):
        return ""
    return f" (the march does NOT hold the stroke: {m['stroke_change_deg']:+.2f} deg, beyond cam.stroke_tolerance_deg)"


def write_animation_result(out, r) -> str:
    """mechanism.gif of an animate stage result (pipeline.AnimationResult)."""
    from .animate import write_animation

    n = write_animation(out.path("mechanism.gif"), r.frames, r.title)
    return f"{r.problem.name}: {n} frames, {r.roller} rollers ({r.which}) -> {out.target / 'mechanism.gif'}"


def codesign_notes(rec: dict) -> str:
    """What the co-design line adds: why the sequential route is kept (an NLP that did
    not converge did not lose: sjtu2022's hit its iteration limit), and a missed target."""
    notes = ""
    if rec["fell_back_to_sequential"] and rec["nlp"]["success"]:
        notes = "; the NLP lost to the sequential route, which is kept"
    elif rec["fell_back_to_sequential"]:
        broke = rec["nlp"].get("what_broke")
        notes = (f"; the NLP did not converge (IPOPT {rec['nlp']['exit_status']}{f'; worst: {broke}' if broke else ''}): "
                 "the sequential route is kept")
    if not rec["meets_target"]:
        notes += f"; below the target yield of {100 * rec['target_yield']:g} %"
    return notes


def write_codesign_result(out, result) -> str:
    """The co-design's folder (report.codesign_report.write_codesign) and its
    line: the yield with its interval and the p95 stuck/slack, against the
    sequential route (robust geometry, then its cam), as the cam Monte Carlo judges both."""
    from .codesign_report import write_codesign

    rec = write_codesign(result, out)
    y, seq = rec["yield"], rec["sequential"]
    lo, hi = y["interval_95"]
    return (f"{result.problem.name} codesign: yield {100 * y['yield']:.2f} % [{100 * lo:.2f}, {100 * hi:.2f}] "
            f"of {y['samples']} builds, p95 stuck/slack {rec['stuck_slack_um']['p95']:.1f} um "
            f"(sequential {seq['stuck_slack_um']['p95']:.1f} um at {100 * seq['yield']['yield']:.2f} %){codesign_notes(rec)} "
            f"-> {out.target}")
