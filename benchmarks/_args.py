"""The benchmarks' one argument parser (issue 27): --help prints the script's
docstring and exits 0; an unknown argument is one line and exit 2, before any
work. Run on its own (make bench runs every file here) it does nothing."""

import argparse


class OneLine(argparse.ArgumentParser):
    def error(self, message):  # argparse's usage line, then its message: one line here
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def parse(doc: str, argv=None, names=None, what: str = "name"):
    """The parsed arguments of a benchmark documented by ``doc``; ``names``: the
    positional values it takes (any number of them, each one of ``names``)."""
    ap = OneLine(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    if names is not None:  # not choices=: argparse refuses an empty list against them
        ap.add_argument(what, nargs="*", metavar=what.upper(), help=f"any of: {', '.join(names)}")
    args = ap.parse_args(argv)
    bad = [v for v in getattr(args, what, []) if v not in names]
    if bad:
        ap.error(f"argument {what.upper()}: invalid choice: {bad[0]!r} (choose from {', '.join(names)})")
    return args
