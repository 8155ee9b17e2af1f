"""The checker judges (issue 42): each mutant of the reference solution -- a one-line change a
student plausibly makes (tests/lab4/mutants.json) -- fails exactly the items it should, and every
other item passes."""
import json
import os
import subprocess

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
LAB4 = os.path.join(HERE, "..", "lab4")
MUTANTS = json.load(open(os.path.join(LAB4, "mutants.json")))
SOLUTION = open(os.path.join(LAB4, "solution", "lab4.py")).read()


@pytest.mark.parametrize("mutant", MUTANTS, ids=[m["name"] for m in MUTANTS])
def test_each_mutant_fails_exactly_its_items(osclab_binary, tmp_path, mutant):
    assert SOLUTION.count(mutant["find"]) == 1, "the mutant's line is not in the solution once"
    (tmp_path / "lab4.py").write_text(SOLUTION.replace(mutant["find"], mutant["replace"]))
    r = subprocess.run([osclab_binary, "check", "lab4", str(tmp_path), "--pairs", "0",
                        "--no-experiments"],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 1, r.stdout + r.stderr
    grade = json.load(open(tmp_path / "check" / "grade.json"))
    failed = sorted(i["item"] for i in grade["items"] if not i["passed"])
    for i in grade["items"]:
        if not i["passed"]:
            print(f"{mutant['name']}: {i['item']}: {i['detail']}")
    assert failed == sorted(mutant["fails"]), r.stdout
