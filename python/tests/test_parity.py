"""Every result carries the command line's `--json` document, field for field and value
for value: the same engine, the same seeded starts, so the floats agree to the last bit
(only `wall_time` differs). Run on every shipped problem, in both models."""

import pytest

import stickslip as ss
from conftest import PROBLEMS, cli_json, without_wall_time

# the simulation model's optimum at cheap settings (the parity, not the optimum, is tested)
SIM_FLAGS = ["--starts", "2", "--modes", "1", "--cycles", "30"]
SIM_KW = dict(starts=2, modes=1, cycles=30)


def same(python_result, cli_document):
    assert without_wall_time(python_result.to_dict()) == without_wall_time(cli_document)


@pytest.mark.parametrize("path", PROBLEMS, ids=lambda p: p.stem)
def test_optimize_formula(path):
    got = ss.Problem.load(path).optimize(model="formula")
    same(got, cli_json("optimize", str(path), "--model", "formula"))


@pytest.mark.parametrize("path", PROBLEMS, ids=lambda p: p.stem)
def test_optimize_simulation(path):
    got = ss.Problem.load(path).optimize(model="simulation", **SIM_KW)
    same(got, cli_json("optimize", str(path), "--model", "simulation", *SIM_FLAGS))


@pytest.mark.parametrize("path", PROBLEMS, ids=lambda p: p.stem)
def test_evaluate_and_simulate(path):
    prob = ss.Problem.load(path)
    same(prob.evaluate(), cli_json("evaluate", str(path)))
    same(prob.evaluate(validate=False), cli_json("evaluate", str(path), "--no-validate"))
    same(prob.simulate(modes=2, damping_ratio=(0.005, 0.05), trajectory=False),
         cli_json("simulate", str(path), "--modes", "2", "--damping-ratio", "0.005,0.05"))


@pytest.mark.parametrize("path", PROBLEMS, ids=lambda p: p.stem)
def test_studies_formula(path):
    prob, p = ss.Problem.load(path), str(path)
    same(prob.pareto(points=4), cli_json("pareto", p, "--points", "4"))
    same(prob.rank(model="formula", piezos=["PZT-5A", "PZT-4"], metals=["brass"]),
         cli_json("rank", p, "--model", "formula", "--piezo", "PZT-5A", "--piezo", "PZT-4",
                  "--metal", "brass"))
    same(prob.sweep("friction", 0.1, 0.4, steps=3),
         cli_json("sweep", p, "--param", "friction", "--from", "0.1", "--to", "0.4", "--steps", "3"))
    same(prob.sweep("body_mass", "1 g", "3 g", steps=3, optimize=True, model="formula", validate=False),
         cli_json("sweep", p, "--param", "body_mass", "--from", "1 g", "--to", "3 g", "--steps", "3",
                  "--optimize", "--model", "formula", "--no-validate"))


def test_study_simulation_model():
    path = str(PROBLEMS[0])
    got = ss.Problem.load(path).sweep("friction", 0.2, 0.3, steps=2, optimize=True, **SIM_KW)
    same(got, cli_json("sweep", path, "--param", "friction", "--from", "0.2", "--to", "0.3",
                       "--steps", "2", "--optimize", *SIM_FLAGS))


def test_frequency_scan_and_materials():
    path = str(PROBLEMS[0])
    same(ss.Problem.load(path).frequency_scan("100 Hz", "400 Hz", 3, modes=1),
         cli_json("simulate", path, "--frequency-scan", "100 Hz", "400 Hz", "3", "--modes", "1"))
    same(ss.materials(), cli_json("materials"))


def test_vertical_motion_and_the_files_own_pair():
    path = str(PROBLEMS[0])
    prob = ss.Problem.load(path)
    same(prob.simulate(vertical=True, modes=1, cycles=30, trajectory=False),
         cli_json("simulate", path, "--vertical", "--modes", "1", "--cycles", "30"))
    ranked = prob.rank(model="formula", piezos=["PZT-4"], metals=["brass"], validate=False)
    # one library pair and the file's own, marked
    assert sorted(r["own"] for r in ranked.ranking) == [False, True]
