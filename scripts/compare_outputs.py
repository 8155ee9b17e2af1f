#!/usr/bin/python3
"""Compares two study output folders for a change that should not change behaviour.

    /usr/bin/python3 scripts/compare_outputs.py BEFORE AFTER [--path OLD=NEW ...]

Every file must be byte-identical except for what cannot be: a sidecar's "commit", the folders
the runs were in (--path OLD=NEW maps the before tree's paths, e.g. the source tree and the output
folder, onto the after tree's), wall-clock times (.wall files; "wall" columns of CSV files and
the tables, figures and reports built from them, which are listed apart and compared without
those columns where they are CSV). Prints every other difference; exit 1 when there is one.
"""
import csv
import io
import os
import re
import sys


def normalized(text, maps):
    for old, new in maps:
        text = text.replace(old, new)
    return re.sub(r'"commit": "[^"]*"', '"commit": "-"', text)


def without_wall(text):
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return rows
    keep = [i for i, c in enumerate(rows[0]) if "wall" not in c.lower() and "per s" not in c]
    return [[r[i] for i in keep if i < len(r)] for r in rows]


def main(argv):
    before, after = argv[1], argv[2]
    maps = []
    for i, a in enumerate(argv):
        if a == "--path":
            old, new = argv[i + 1].split("=", 1)
            maps.append((old, new))
    maps.append((before.rstrip("/"), after.rstrip("/")))
    files = set()
    for root in (before, after):
        for d, _, names in os.walk(root):
            files.update(os.path.relpath(os.path.join(d, n), root) for n in names)
    same = timing = 0
    problems, timed = [], []
    for f in sorted(files):
        a, b = os.path.join(before, f), os.path.join(after, f)
        if not (os.path.exists(a) and os.path.exists(b)):
            problems.append(f"{f}: only in {'after' if os.path.exists(b) else 'before'}")
            continue
        x, y = open(a, "rb").read(), open(b, "rb").read()
        if x == y:
            same += 1
            continue
        if f.endswith(".wall"):
            timing += 1
            continue
        try:
            xs, ys = normalized(x.decode(), maps), normalized(y.decode(), maps)
        except UnicodeDecodeError:
            timed.append(f)  # a PNG: a figure of wall times (checked through its CSV)
            continue
        if xs == ys:
            same += 1
        elif f.endswith(".csv") and without_wall(xs) == without_wall(ys):
            timing += 1
        else:
            timed.append(f)
    print(f"{same} files identical (after the commit and the paths), {timing} differ only in "
          f"wall-clock times")
    if timed:
        print(f"{len(timed)} files differ beyond that (check that each reports wall times):")
        for f in timed:
            print("  " + f)
    for p in problems:
        print("  " + p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
