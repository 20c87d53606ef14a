"""The robust keywords of `evaluate` and `optimize`: `samples`, `tolerances` and `objective`
give the command line's `--json` document of `--samples`, of a file with that
`[tolerances]` table and of `--objective`, to the last bit (the same engine on the same
seeded sample; only `wall_time` differs), and bad input is refused naming its keyword or key
and value. Samples are few (4) and the searches cheap, so that each call takes seconds."""

import subprocess

import pytest

import stickslip as ss
from conftest import ROOT, binary, cli_json, without_wall_time

TOLERANT = ROOT / "problems" / "pzt5a_brass_quad_tolerances.toml"
# the same quad without its [tolerances] table
PLAIN = ROOT / "problems" / "pzt5a_brass_quad.toml"
# TOLERANT's [tolerances] table as a dict
SHIPPED = {
    "piezo_thickness": "5%",
    "leg_length": "2%",
    "leg_width": "2%",
    "friction": [0.25, 0.35],
    "damping_ratio": [0.005, 0.02],
    "min_speed": "20 mm/s",
    "samples": 64,
}
# a cheap search: the parity, not the optimum, is tested
SEARCH_FLAGS = ["--starts", "2", "--modes", "1"]
SEARCH_KW = dict(starts=2, modes=1)


def same(python_result, cli_document, but=()):
    """The documents agree but for `wall_time` and the keys `but`."""
    got = {k: v for k, v in without_wall_time(python_result.to_dict()).items() if k not in but}
    want = {k: v for k, v in without_wall_time(cli_document).items() if k not in but}
    assert got == want


def test_evaluate_samples_is_the_clis_flag():
    got = ss.Problem.load(TOLERANT).evaluate(samples=4)
    same(got, cli_json("evaluate", str(TOLERANT), "--samples", "4"))
    assert got.robustness["samples"] == 4
    assert len(got.robustness["cases"]) == 4


def test_a_tolerances_dict_is_the_files_table():
    # the plain quad with the tolerant file's table as a dict is the tolerant file: the
    # documents differ only in the problem they name
    got = ss.Problem.load(PLAIN).evaluate(tolerances=SHIPPED, samples=4)
    same(got, cli_json("evaluate", str(TOLERANT), "--samples", "4"), but=("problem",))


def test_a_tolerances_dict_replaces_the_files_table_and_samples_applies_on_top():
    prob = ss.Problem.load(TOLERANT)
    own = {"leg_width": "0.1 mm", "samples": 3, "seed": 7}
    r = prob.evaluate(tolerances=own).robustness
    assert r["samples"] == 3
    # only the leg width spreads: every case has the file's floor (mu 0.3, its [substrate]),
    # one damping ratio (its [simulation]'s) and the [design]'s other variables
    design = prob.evaluate(validate=False).design
    widths = [c["design"]["leg_width"] for c in r["cases"]]
    for case in r["cases"]:
        assert case["design"]["leg_length"] == design["leg_length"]
        assert case["static_friction"] == case["kinetic_friction"] == 0.3
    assert len({c["damping_ratio"] for c in r["cases"]}) == 1
    # within the half-width of 0.1 mm about the nominal width (the sample's own rounding)
    assert all(abs(w - design["leg_width"]) <= 1e-4 * (1 + 1e-12) for w in widths)
    assert len(set(widths)) == 3
    assert prob.evaluate(tolerances=own, samples=2).robustness["samples"] == 2


def test_optimize_samples_is_the_clis_flag():
    got = ss.Problem.load(TOLERANT).optimize(samples=4, cycles=30, **SEARCH_KW)
    same(got, cli_json("optimize", str(TOLERANT), "--samples", "4", "--cycles", "30",
                       *SEARCH_FLAGS))
    assert got.robustness["samples"] == 4


@pytest.mark.parametrize("goal, figure", [
    ("p10", lambda r: r["speed"]["p10"]),
    ("yield", lambda r: r["yield"]),
], ids=["p10", "yield"])
def test_optimize_objective_is_the_clis_robust_optimum(goal, figure):
    got = ss.Problem.load(TOLERANT).optimize(objective=goal, samples=4, **SEARCH_KW)
    want = cli_json("optimize", str(TOLERANT), "--objective", goal, "--samples", "4",
                    *SEARCH_FLAGS)
    same(got, want)
    assert got.objective["goal"] == goal
    # the robust optimum's figure is at least the nominal optimum's on the same samples
    # (the search keeps the nominal optimum otherwise)
    assert figure(got.robustness) >= figure(got.objective["nominal"]["robustness"])


@pytest.mark.parametrize("entry, key, value", [
    ({"friction": [0.35, 0.25]}, "tolerances.friction", "[0.35, 0.25]"),
    ({"leg_length": "150%"}, "tolerances.leg_length", "150%"),
    ({"leg_length": "2 V"}, "tolerances.leg_length", "2 V"),
    ({"frction": [0.25, 0.35]}, "tolerances.frction", "unknown field"),
    ({"leg_width": "2%", "samples": 0}, "tolerances.samples", "0"),
    ({"leg_width": object()}, "tolerances.leg_width", "object"),
    ({"samples": 8}, "tolerances", "no spread"),
])
def test_a_bad_tolerances_entry_names_its_key_and_value(entry, key, value):
    with pytest.raises(ss.ProblemError) as e:
        ss.Problem.load(PLAIN).evaluate(tolerances=entry)
    assert e.value.key == key
    assert value in str(e.value)
    # the dict has no line in any file
    assert e.value.line is None


def test_tolerances_must_be_a_dict():
    with pytest.raises(ss.ProblemError) as e:
        ss.Problem.load(PLAIN).evaluate(tolerances=[0.25, 0.35])
    assert e.value.key == "tolerances"
    assert "[0.25, 0.35]" in str(e.value)


def test_samples_without_tolerances_is_the_clis_error():
    with pytest.raises(ss.ProblemError) as e:
        ss.Problem.load(PLAIN).evaluate(samples=4)
    assert e.value.key == "samples"
    assert "has no [tolerances] table to sample" in str(e.value) and "4" in str(e.value)
    exe = binary()
    if exe.exists():
        out = subprocess.run([str(exe), "evaluate", str(PLAIN), "--samples", "4"],
                             capture_output=True, text=True, cwd=ROOT)
        assert out.returncode == 2
        assert "has no [tolerances] table to sample" in out.stderr


def test_a_robust_objective_needs_tolerances_and_the_simulation_model():
    plain, tolerant = ss.Problem.load(PLAIN), ss.Problem.load(TOLERANT)
    with pytest.raises(ss.ProblemError) as e:
        plain.optimize(objective="p10")
    assert e.value.key == "objective"
    assert '"p10"' in str(e.value) and "[tolerances]" in str(e.value)
    with pytest.raises(ss.ProblemError) as e:
        tolerant.optimize(objective="yield", model="formula")
    assert e.value.key == "objective"
    assert '"yield"' in str(e.value) and 'model="formula"' in str(e.value)
    with pytest.raises(ss.ProblemError) as e:
        tolerant.optimize(objective="p50")
    assert e.value.key == "objective" and '"p50"' in str(e.value)


def test_the_files_objective_is_the_default():
    text = TOLERANT.read_text() + '\n[optimize]\nobjective = "p10"\n'
    prob = ss.Problem.from_toml(text)
    # the file's robust objective is the simulation model's, as the keyword's is
    with pytest.raises(ss.ProblemError) as e:
        prob.optimize(model="formula")
    assert e.value.key == "objective" and '"p10"' in str(e.value)
    # and the keyword overrides it: nominal with the formula model runs
    assert prob.optimize(model="formula", objective="nominal").status == "optimal"
