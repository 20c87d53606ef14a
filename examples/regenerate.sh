#!/usr/bin/env bash
# The user guide's worked examples (docs/src/examples/), run from the built binary.
#
#   examples/regenerate.sh           rewrite the committed outputs and plots
#   examples/regenerate.sh --check   run them afresh and compare with the committed ones
#
# The binary is target/release/stickslip (`cargo build --release`), or $STICKSLIP_BIN. Every
# command runs in a scratch folder with the paths a user types from the repository's folder
# (problems/NAME.toml), so no output names this machine's folders. The check masks what
# changes from run to run or from release to release (wall times, dates, the version) and
# fails on any other difference, text or plot; it prints each example's wall time.
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${STICKSLIP_BIN:-$root/target/release/stickslip}"
dest="$root/docs/src/examples"
mode=write
case "${1:-}" in
  "") ;;
  --check) mode=check ;;
  *) echo "usage: $0 [--check]" >&2; exit 2 ;;
esac
if [ ! -x "$bin" ]; then
  echo "no binary at $bin: run \`cargo build --release\` first, or set STICKSLIP_BIN" >&2
  exit 2
fi

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# What may differ between two honest runs: wall times, dates, the tool's version.
mask() {
  sed -E \
    -e 's/wall time [0-9.]+ ?[a-z]*/wall time (masked)/g' \
    -e 's/"wall_time": *[0-9.eE+-]+/"wall_time": (masked)/g' \
    -e 's/[0-9]{4}-[0-9]{2}-[0-9]{2}/(date)/g' \
    -e 's/stickslip [0-9]+\.[0-9]+\.[0-9]+[^ ]*/stickslip (version)/g' \
    -e 's/"version": *"[^"]*"/"version": (masked)/g' \
    "$1"
}

# example NAME: runs the commands of NAME (a function below) in a folder of its own that
# holds a copy of problems/, as a user runs them from the repository's folder, and prints
# its wall time.
example() {
  local name="$1" start end
  mkdir -p "$work/$name/problems"
  cp "$root"/problems/*.toml "$work/$name/problems/"
  start=$(date +%s%N)
  (cd "$work/$name" && "$name")
  end=$(date +%s%N)
  printf '  %-18s %5d ms\n' "$name" $(((end - start) / 1000000))
}

# The fastest leg for a floor: the template `init` writes (PZT-5A on brass, four legs, a 2 g
# body, a floor of friction 0.3), optimised in simulation, handed on and simulated.
fastest-leg() {
  "$bin" init my_robot.toml > /dev/null
  "$bin" optimize my_robot.toml --out best.toml --quiet > optimize.txt 2>&1
  "$bin" simulate best.toml --plot gait.png --quiet > simulate.txt 2>&1
}

# A front for a paper figure: speed against roughness tolerance in the formula model, each
# point with the simulation's verdict, and its data as CSV.
paper-front() {
  "$bin" pareto problems/pzt5a_brass_quad.toml --points 5 --plot front.png --csv front.csv \
    --quiet > pareto.txt 2>&1
}

# A ranking of materials: every library pair optimised in the formula model, each with the
# simulation's verdict.
material-ranking() {
  "$bin" rank problems/pzt4_aluminium_biped.toml --model formula --plot rank.png \
    --csv rank.csv --quiet > rank.txt 2>&1
}

echo "examples (wall time):"
example fastest-leg
example paper-front
example material-ranking

# The files each example keeps.
files=(
  fastest-leg/my_robot.toml fastest-leg/optimize.txt fastest-leg/best.toml
  fastest-leg/simulate.txt fastest-leg/gait.png
  paper-front/pareto.txt paper-front/front.csv paper-front/front.png
  material-ranking/rank.txt material-ranking/rank.csv material-ranking/rank.png
)

if [ "$mode" = write ]; then
  for f in "${files[@]}"; do
    mkdir -p "$dest/$(dirname "$f")"
    cp "$work/$f" "$dest/$f"
  done
  echo "wrote ${#files[@]} files under docs/src/examples/"
  exit 0
fi

status=0
for f in "${files[@]}"; do
  if [ ! -f "$dest/$f" ]; then
    echo "missing: docs/src/examples/$f (run examples/regenerate.sh)" >&2
    status=1
    continue
  fi
  case "$f" in
    *.png)
      if ! cmp -s "$dest/$f" "$work/$f"; then
        echo "differs: docs/src/examples/$f (a plot)" >&2
        status=1
      fi
      ;;
    *)
      if ! diff -u --label "committed $f" --label "fresh $f" \
        <(mask "$dest/$f") <(mask "$work/$f") >&2; then
        status=1
      fi
      ;;
  esac
done
if [ "$status" -ne 0 ]; then
  echo "examples: the committed outputs are stale; regenerate them with examples/regenerate.sh" >&2
  exit 1
fi
echo "examples: ${#files[@]} files match"
