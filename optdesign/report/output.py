"""Moved to optdesign/output.py (the package's floor); this name stays for
branches written before the move and can go once none imports it."""

from ..output import *  # noqa: F403
from ..output import OutputDir, SubDir, check_target, keep_all_but, keep_matching, recover  # noqa: F401
