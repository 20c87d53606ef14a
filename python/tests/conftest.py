"""Shared helpers: the shipped problems and the command line's JSON for parity tests."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
PROBLEMS = sorted((ROOT / "problems").glob("*.toml"))


def binary() -> pathlib.Path:
    """The release binary: $STICKSLIP_BIN, else $CARGO_TARGET_DIR's or target/'s."""
    if "STICKSLIP_BIN" in os.environ:
        return pathlib.Path(os.environ["STICKSLIP_BIN"])
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    return target / "release" / "stickslip"


def cli_json(*args: str) -> dict:
    """`stickslip ARGS --json` parsed; any exit code with a JSON document on stdout counts."""
    exe = binary()
    if not exe.exists():
        pytest.skip(f"no stickslip binary at {exe} (cargo build --release)")
    out = subprocess.run([str(exe), *args, "--json"], capture_output=True, text=True, cwd=ROOT)
    assert out.stdout, f"stickslip {' '.join(args)}: no output, stderr: {out.stderr}"
    return json.loads(out.stdout)


def without_wall_time(v):
    """The document without `wall_time` (the one field that differs between two runs)."""
    if isinstance(v, dict):
        return {k: without_wall_time(x) for k, x in v.items() if k != "wall_time"}
    if isinstance(v, list):
        return [without_wall_time(x) for x in v]
    return v
