"""The Python side: arrays and their units, a given design, errors with key and line."""

import re

import numpy as np
import pytest

import stickslip as ss
from conftest import PROBLEMS, ROOT

BIPED = ROOT / "problems" / "pzt4_aluminium_biped.toml"


def test_trajectory_arrays_have_one_shape_and_si_units():
    prob = ss.Problem.load(BIPED)
    sim = prob.simulate(modes=1, cycles=40)
    n = sim.time.shape
    for name in ["voltage", "tip", "body", "centre_of_mass", "friction", "slipping"]:
        assert getattr(sim, name).shape == n, name
    assert sim.slipping.dtype == bool
    design = prob.evaluate(validate=False).design
    period = 1.0 / design["frequency"]
    # 40 periods from rest, in seconds: the last sample ends the last period (rounding only)
    assert 0.0 < sim.time[0] < period  # samples follow each exact step from rest at t = 0
    assert sim.time[-1] == pytest.approx(40 * period, rel=1e-9)
    assert np.all(np.diff(sim.time) >= 0.0)
    # the sawtooth of eq. 1 swings between -V0 and V0 (volts)
    assert np.max(np.abs(sim.voltage)) == pytest.approx(design["voltage"], rel=1e-6)
    # metres: the body's mean step over the last averaged periods is the report's step
    # length (both from the same positions; tolerance for the interpolation of samples)
    k = sim.averaged_periods
    t_end = sim.time[-1]
    body_then = np.interp(t_end - k * period, sim.time, sim.body)
    mean_step = (sim.body[-1] - body_then) / k
    assert mean_step == pytest.approx(sim.simulated["step_length"], rel=1e-6, abs=1e-12)


def test_front_columns_are_arrays_of_its_points():
    front = ss.Problem.load(BIPED).pareto(points=5, validate=False)
    assert front.tau.shape == front.speed.shape == front.mu_max.shape == (len(front.points),)
    assert np.array_equal(front.speed, [p["speed"] for p in front.points])
    # epsilon-constraint: each point's mu_max reaches its target tau (within the solver's
    # feasibility tolerance, 1e-7 of the target)
    assert np.all(front.mu_max >= front.tau * (1 - 1e-7))


def test_a_fronts_simulated_speeds_and_verdicts_are_arrays_of_its_points():
    front = ss.Problem.load(BIPED).pareto(points=4)
    n = len(front.points)
    assert front.simulated_speed.shape == front.verdict.shape == (n,)
    # each array element is its point's document entry: the validation's speed and verdict
    for i, p in enumerate(front.points):
        assert front.simulated_speed[i] == p["simulated_speed"]
        assert front.verdict[i] == p["validation"]["verdict"]
    assert set(front.verdict) <= {"walks", "walks_slower", "unsettled", "slips", "backwards"}
    # not simulated: NaN speeds and empty verdicts, still one a point
    quick = ss.Problem.load(BIPED).pareto(points=4, validate=False)
    assert np.all(np.isnan(quick.simulated_speed))
    assert list(quick.verdict) == [""] * len(quick.points)


def without_table(text: str, name: str) -> str:
    """`text` without its table `[name]`: the header line and its keys, to the next header."""
    return re.sub(rf"(?ms)^\[{name}\].*?(?=^\[)", "", text)


def test_a_missing_table_is_placed_at_the_files_last_line():
    # the error points at the start of the last line with text, where the table is added
    # (the quad's [design] gives every variable, so it reads without [bounds])
    text = (ROOT / "problems" / "pzt5a_brass_quad.toml").read_text()
    no_bounds = without_table(text, "bounds")
    assert "\n[bounds]" not in no_bounds and "\n[constraints]" in no_bounds
    with pytest.raises(ss.ProblemError) as e:
        ss.Problem.from_toml(no_bounds).optimize(model="formula")
    last = len(no_bounds.rstrip().splitlines())
    assert (e.value.key, e.value.line, e.value.column) == ("bounds", last, 1)
    # a table every command needs is missing when the file is read
    no_robot = without_table(text, "robot")
    with pytest.raises(ss.ProblemError) as e:
        ss.Problem.from_toml(no_robot)
    last = len(no_robot.rstrip().splitlines())
    assert (e.value.key, e.value.line, e.value.column) == ("robot", last, 1)


def test_a_given_design_is_what_the_problem_file_would_say():
    prob = ss.Problem.load(BIPED)
    fixed = prob.evaluate(validate=False)
    # the same design as a dict of texts with units and of SI numbers: the same result
    as_si = prob.evaluate(design=fixed.design, validate=False)
    assert as_si.to_dict() == fixed.to_dict()
    d = dict(fixed.design, leg_length="9 mm")
    moved = prob.evaluate(design=d, validate=False)
    assert moved.design["leg_length"] == pytest.approx(9e-3, rel=1e-15)


def test_a_python_keyword_key_is_an_attribute_with_a_trailing_underscore():
    r = ss.Result({"lambda": 2.0, "speed": 1.0})
    assert r.lambda_ == 2.0 and r.speed == 1.0 and r["lambda"] == 2.0
    assert "lambda_" in dir(r)
    with pytest.raises(AttributeError):
        r.missing


def test_bad_value_names_key_line_and_column():
    text = BIPED.read_text()
    lines = text.splitlines()
    i = next(n for n, l in enumerate(lines) if l.startswith("leg_length"))
    lines[i] = 'leg_length = ["3 kg", "15 mm"]'
    with pytest.raises(ss.ProblemError) as e:
        ss.Problem.from_toml("\n".join(lines))
    assert isinstance(e.value, ValueError)
    assert e.value.key == "bounds.leg_length"
    # the line we changed (from 1), the column (from 1) where its value, the array, begins
    assert e.value.line == i + 1
    assert e.value.column == lines[i].index("[") + 1


@pytest.mark.parametrize("content", [None, b"\xff\xfe\x00binary", b"\x00\x01\x02"],
                         ids=["missing", "not-utf8", "binary"])
def test_every_unloadable_file_raises_a_problem_error(tmp_path, content):
    path = tmp_path / "p.toml"
    if content is not None:
        path.write_bytes(content)
    with pytest.raises(ss.ProblemError) as e:
        ss.Problem.load(path)
    assert e.value.path == str(path)


def test_a_folder_is_not_a_problem_file(tmp_path):
    with pytest.raises(ss.ProblemFileError):
        ss.Problem.load(tmp_path)


def test_bad_arguments_name_the_argument():
    prob = ss.Problem.load(BIPED)
    with pytest.raises(ss.ProblemError) as e:
        prob.optimize(model="magic")
    assert e.value.key == "model"
    with pytest.raises(ss.ProblemError) as e:
        prob.simulate(damping_ratio=1.5)
    assert e.value.key == "damping_ratio"
    with pytest.raises(ss.ProblemError) as e:
        prob.evaluate(design={"leg_length": "3 kg"})
    assert e.value.key == "design.leg_length"
    with pytest.raises(ss.ProblemError) as e:
        prob.rank(piezos=["unobtainium"])
    assert e.value.key == "piezo"


def test_rayleigh_damping_by_keyword_is_the_files_rayleigh_damping():
    # the same settings in [simulation] and as keywords: the same simulation, to the bit
    lines = ['damping_model = "rayleigh"', "rayleigh_ratios = [0.01, 0.02]",
             'rayleigh_frequencies = ["100 Hz", "1 kHz"]']
    text = BIPED.read_text() + "\n[simulation]\n" + "\n".join(lines) + "\n"
    in_file = ss.Problem.from_toml(text).simulate(modes=2, cycles=30, trajectory=False)
    by_keyword = ss.Problem.load(BIPED).simulate(
        modes=2, cycles=30, trajectory=False, damping_model="rayleigh",
        rayleigh_ratios=(0.01, 0.02), rayleigh_frequencies=("100 Hz", "1 kHz"))
    assert in_file.problem["file"] is None
    assert in_file.simulated == by_keyword.simulated
    with pytest.raises(ss.ProblemError) as e:
        ss.Problem.load(BIPED).simulate(damping_model="rayleigh", trajectory=False)
    assert e.value.key == "rayleigh_ratios"
    with pytest.raises(ss.ProblemError) as e:
        ss.Problem.load(BIPED).simulate(damping_model="rayleigh", rayleigh_ratios=(0.01, 0.02),
                                        rayleigh_frequencies=(1e3, 1e2), trajectory=False)
    assert e.value.key == "rayleigh_frequencies"


def test_vertical_trajectory_has_normal_force_and_flight_flags():
    sim = ss.Problem.load(BIPED).simulate(modes=1, cycles=20, vertical=True)
    n = sim.time.shape
    assert sim.normal_force.shape == sim.tip_height.shape == sim.flying.shape == n
    assert sim.flying.dtype == bool
    # the tip never goes below the floor (metres, rounding of the contact solve only)
    assert np.min(sim.tip_height) >= -1e-12
