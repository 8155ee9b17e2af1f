"""osclab's command line under Python, for controllers written in Python (docs/controllers.md,
"From the command line"):

    /usr/bin/python3 -m osclab sweep spec.yaml --out DIR --controllers mine.py
    /usr/bin/python3 -m osclab study_robustness --quick --controllers mine.py --controller mytrack

runs the same program as `osclab ...` (or `study_...`) in this process, so that `--controllers
MODULE.py` (and a sweep spec's `controllers:` naming one) imports the module here: its
osclab_controllers() returns {name: controller}. The programs hand such a command line to this
by themselves; this entry is for running it directly.
"""
import sys

from . import _osclab


def main(argv):
    if len(argv) >= 1 and argv[0].startswith("study_"):
        return _osclab._command_line(argv)
    return _osclab._command_line(["osclab"] + argv)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
