"""``python -m optdesign``: the command line."""

try:
    from .cli import run
except KeyboardInterrupt:  # a Ctrl-C while the command line's own modules load: one line, no traceback
    import sys

    sys.stderr.write("optdesign: interrupted; nothing written, the old results are unchanged\n")
    raise SystemExit(130) from None

if __name__ == "__main__":
    run()
