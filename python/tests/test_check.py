"""`check` from Python: the command line's regression check of the shipped optima, the same
JSON document, and blessing into a folder of its own."""

import json
import shutil

import pytest

import stickslip as ss
from conftest import PROBLEMS, ROOT, cli_json


def test_check_is_the_command_lines_on_the_shipped_problems():
    # the formula model's optima of every shipped problem against problems/expected
    got = ss.check(ROOT / "problems", model="formula")
    want = cli_json("check", str(ROOT / "problems"), "--model", "formula")
    assert got.to_dict() == want
    assert got.passed and [p["result"] for p in got.problems] == ["ok"] * len(PROBLEMS)


def test_one_file_is_checked_in_its_folder():
    path = PROBLEMS[0]
    got = ss.check(path, model="formula")
    assert [p["problem"] for p in got.problems] == [path.stem]
    assert got.folder == str(path.parent)


def test_bless_writes_the_expected_files_and_a_moved_speed_fails(tmp_path):
    for p in PROBLEMS:
        shutil.copy(p, tmp_path)
    missing = ss.check(tmp_path, model="formula")
    assert not missing.passed
    assert {p["result"] for p in missing.problems} == {"missing_expected"}
    blessed = ss.check(tmp_path, model="formula", bless=True)
    assert blessed.passed and {p["result"] for p in blessed.problems} == {"blessed"}
    # the blessed record is the command line's record of the same optimum
    assert ss.check(tmp_path, model="formula").to_dict() == cli_json(
        "check", str(tmp_path), "--model", "formula")
    # a speed 1e-3 above the optimum's: moved beyond rtol 1e-6, by exactly that much
    stem = PROBLEMS[0].stem
    expected = tmp_path / "expected" / f"{stem}.json"
    record = json.loads(expected.read_text())
    speed = record["formula"]["speed"]
    record["formula"]["speed"] = speed * 1.001
    expected.write_text(json.dumps(record))
    moved = ss.check(tmp_path, model="formula")
    assert not moved.passed
    row = next(p for p in moved.problems if p["problem"] == stem)
    assert row["result"] == "moved"
    change = next(c for c in row["changes"] if c["quantity"] == "formula: speed")
    # relative change |new - old| / max(|old|, |new|) = 0.001 / 1.001
    assert change["relative_change"] == pytest.approx(0.001 / 1.001, rel=1e-9)
    assert moved.to_dict() == cli_json("check", str(tmp_path), "--model", "formula")
    # blessing only this problem rewrites it and passes again
    again = ss.check(tmp_path, model="formula", bless=stem)
    assert [p["result"] for p in again.problems] == ["blessed"]
    assert ss.check(tmp_path, model="formula").passed


def test_bad_check_arguments_name_the_argument(tmp_path):
    with pytest.raises(ss.ProblemError) as e:
        ss.check(ROOT / "problems", rtol=-1.0)
    assert e.value.key == "rtol"
    with pytest.raises(ss.ProblemError) as e:
        ss.check(ROOT / "problems", bless="no_such_problem")
    assert e.value.key == "bless"
    with pytest.raises(ss.ProblemError):
        ss.check(tmp_path)  # no problem files
