"""Per-module score of `make mutants` (mutmut 3 keeps each mutant's exit code in mutants/**/*.py.meta).

    .venv/bin/python tests/mutmut_scores.py [--sample] [-v] [--names] [module ...]

Killed: the tests failed (exit 1) or the mutant timed out. ``--sample``: only the
mutants numbered 1, 11, 21, ... of each function (the stated sample of
docs/validation.md, "Mutation testing"); ``-v``: list the ones not killed;
``--names``: print the selected mutants' names (for ``mutmut run``) instead."""

import glob
import json
import re
import sys

KILLED = {1, 3, -24, 36, 152, 255, -9}  # failed, or timed out (mutmut's own "timeout" codes)
STATUS = {0: "survived", 33: "no test", 34: "skipped", 37: "type check"}


def main(argv):
    modules = [a for a in argv if not a.startswith("-")]
    for meta in sorted(glob.glob("mutants/optdesign/**/*.py.meta", recursive=True)):
        mod = meta[len("mutants/"):-len(".meta")]
        if modules and not any(m in mod for m in modules):
            continue
        codes = json.load(open(meta))["exit_code_by_key"]
        if "--sample" in argv:
            codes = {k: v for k, v in codes.items() if int(re.search(r"_(\d+)$", k).group(1)) % 10 == 1}
        if "--names" in argv:
            print("\n".join(codes))
            continue
        done = {k: v for k, v in codes.items() if v is not None}
        if not done:
            continue
        killed = sum(v in KILLED for v in done.values())
        print(f"{mod}: {killed}/{len(done)} killed ({100 * killed / len(done):.1f} %), {len(codes) - len(done)} not run")
        if "-v" in argv:
            for k, v in done.items():
                if v not in KILLED:
                    print(f"    {STATUS.get(v, v)}: {k}")


if __name__ == "__main__":
    main(sys.argv[1:])
