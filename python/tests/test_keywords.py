"""The module's own names, its version, and the keywords' limits, each the engine's constant
of `src/problem/limits.rs` (read from the source, so that a changed limit moves both)."""

import re

import pytest

import stickslip as ss
from conftest import ROOT

BIPED = ROOT / "problems" / "pzt4_aluminium_biped.toml"


def constant(path: str, name: str) -> int:
    """The value of `pub const NAME: usize = VALUE;` in the crate's file `path`."""
    text = (ROOT / path).read_text()
    found = re.search(rf"pub const {name}: usize = ([0-9_]+);", text)
    assert found, f"{name} in {path}"
    return int(found.group(1).replace("_", ""))


LIMITS = "src/problem/limits.rs"
CALLS = [
    ("modes", LIMITS, "MAX_MODES", lambda p, n: p.simulate(modes=n, trajectory=False)),
    ("cycles", LIMITS, "MAX_CYCLES", lambda p, n: p.simulate(cycles=n, trajectory=False)),
    ("max_cycles", LIMITS, "MAX_CYCLES", lambda p, n: p.evaluate(max_cycles=n)),
    ("starts", LIMITS, "MAX_STARTS", lambda p, n: p.optimize(starts=n)),
    ("threads", LIMITS, "MAX_THREADS", lambda p, n: p.optimize(model="formula", threads=n)),
    ("steps", LIMITS, "MAX_STEPS", lambda p, n: p.sweep("friction", 0.2, 0.3, steps=n)),
    ("count", LIMITS, "MAX_SCAN_POINTS", lambda p, n: p.frequency_scan(100, 200, n)),
    # checked before the problem's tolerances are looked for (the biped has none)
    ("samples", LIMITS, "MAX_SAMPLES", lambda p, n: p.evaluate(samples=n)),
    ("points", "src/pareto/mod.rs", "MAX_POINTS", lambda p, n: p.pareto(points=n)),
]


@pytest.mark.parametrize("key, path, name, call", CALLS, ids=[c[0] for c in CALLS])
def test_each_keyword_stops_one_past_the_engines_limit(key, path, name, call):
    limit = constant(path, name)
    with pytest.raises(ss.ProblemError) as e:
        call(ss.Problem.load(BIPED), limit + 1)
    assert e.value.key == key
    assert f"to {limit}, got {limit + 1}" in str(e.value)


def test_dir_holds_only_the_api():
    public = {name for name in dir(ss) if not name.startswith("_")}
    assert public == set(ss.__all__) | {"errors"}


def test_the_version_is_the_crates():
    cargo = (ROOT / "Cargo.toml").read_text()
    version = re.search(r'^version = "([^"]+)"', cargo, re.MULTILINE).group(1)
    assert ss.__version__ == version
    assert ss.materials()["version"] == version
