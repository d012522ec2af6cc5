#!/usr/bin/env bash
# CLI contract of `wolf`: exit status 0 success, 1 run failure, 2 invalid
# input; every located error printed; a complete file readable by h5py.
# Usage: test_cli.sh WOLF_BINARY PROJECT_DIR
set -uo pipefail
wolf=$1
project=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/limited"
failures=0

expect_status() {  # expected-status description command...
  local expected=$1 what=$2
  shift 2
  "$@" >"$work/stdout" 2>"$work/stderr"
  local status=$?
  if [[ $status -ne $expected ]]; then
    echo "FAIL: $what: exit $status, expected $expected"
    sed 's/^/  stderr: /' "$work/stderr"
    failures=$((failures + 1))
  else
    echo "ok: $what (exit $status)"
  fi
}

expect_in() {  # file pattern description
  if ! grep -qF -- "$2" "$1"; then
    echo "FAIL: $3: '$2' not found in"
    sed 's/^/  /' "$1"
    failures=$((failures + 1))
  fi
}

demo=$project/scenarios/formation_demo.yaml

expect_status 0 "--version" "$wolf" --version
expect_in "$work/stdout" "wolf " "--version output"
# docs/output-format.md is the schema the writer checks every dataset against.
expect_status 0 "schema" "$wolf" schema
if diff -u "$project/docs/output-format.md" "$work/stdout" >"$work/diff"; then
  echo "ok: docs/output-format.md is wolf schema's output"
else
  echo "FAIL: docs/output-format.md differs from wolf schema (regenerate it):"
  head -20 "$work/diff"
  failures=$((failures + 1))
fi

expect_status 0 "validate the default scenario" "$wolf" validate "$demo" --config "$project/configs/default.yaml"

cat >"$work/broken.yaml" <<'YAML'
name: broken
duration_s: -1
agents:
  - name: a
    model: double_integrator
    dim: 5
    speed: 3
    initial_state: {position_m: [0, 0, 0], velocity_m_s: [0, 0, 0]}
YAML
expect_status 2 "validate a broken file" "$wolf" validate "$work/broken.yaml"
expect_in "$work/stderr" "broken.yaml:2:13: duration_s: must be positive, got -1" "located error 1"
expect_in "$work/stderr" "broken.yaml:6:10: agents[0].dim: must be in [1, 3], got 5" "located error 2"
expect_in "$work/stderr" "broken.yaml:7:5: agents[0].speed: unknown key" "located error 3"

expect_status 2 "bad --set value" "$wolf" validate "$demo" --set agents.inspector.mass_kg=-1
expect_in "$work/stderr" "--set[1]:1:" "override location"

expect_status 2 "unknown option" "$wolf" run "$demo" --frobnicate
expect_status 2 "missing scenario file" "$wolf" run "$work/none.yaml" -o "$work/x.h5"
expect_status 2 "unwritable output directory" "$wolf" run "$demo" -o "$work/no/such/dir/out.h5"

expect_status 0 "run the default scenario" "$wolf" run "$demo" -o "$work/demo.h5" --seed 7
expect_in "$work/stdout" "wrote $work/demo.h5" "run summary"
/usr/bin/python3 - "$work/demo.h5" <<'PY' || failures=$((failures + 1))
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    assert f.attrs["complete"] == 1, "complete flag"
    assert f.attrs["seed"] == 7, "seed"
    x = f["agents/inspector/truth/x"]
    assert x.shape[1] == 12 and x.shape[0] == f["agents/inspector/truth/t_s"].shape[0]
    assert list(x.attrs["columns"])[0] == "r_DC_H_m[0]"
print("ok: h5py reads a complete file")
PY

expect_status 0 "quiet run" "$wolf" run "$demo" -o "$work/quiet.h5" --quiet
[[ -s "$work/stdout" ]] && { echo "FAIL: --quiet printed output"; failures=$((failures + 1)); }

expect_status 1 "integrator failure" "$wolf" run "$demo" -o "$work/fail.h5" --set integrator.max_steps=5
expect_in "$work/stderr" "too_much_work" "failure status named"
if compgen -G "$work/fail.h5*" >/dev/null; then
  echo "FAIL: a failed run left a file"
  failures=$((failures + 1))
fi

disturbed=(--set 'disturbance={fraction_of_control: 0.03, interval_s: 5.0}')
expect_status 0 "disturbed run, seed 11" "$wolf" run "$demo" -o "$work/d11.h5" --seed 11 "${disturbed[@]}"
expect_status 0 "disturbed run, seed 11 again" "$wolf" run "$demo" -o "$work/d11b.h5" --seed 11 "${disturbed[@]}"
expect_status 0 "disturbed run, seed 12" "$wolf" run "$demo" -o "$work/d12.h5" --seed 12 "${disturbed[@]}"
/usr/bin/python3 - "$work" <<'PY' || failures=$((failures + 1))
import sys, h5py, numpy as np
w = sys.argv[1]
def read(name, path):
    with h5py.File(f"{w}/{name}.h5", "r") as f:
        return f[path][:]
x = "agents/inspector/truth/x"
assert np.array_equal(read("d11", x), read("d11b", x)), "same seed, different numbers"
assert not np.array_equal(read("d11", x), read("d12", x)), "different seeds, same numbers"
u, d = read("d11", "agents/inspector/truth/u"), read("d11", "agents/inspector/truth/d")
for b in (slice(0, 3), slice(3, 6)):
    assert np.all(np.linalg.norm(d[:, b], axis=1) <= 0.03 * np.linalg.norm(u[:, b], axis=1) + 1e-15)
assert np.abs(d).max() > 0, "no disturbance applied"
print("ok: disturbance reproducible from the seed and bounded")
PY

expect_status 0 "falcon mode on the crossing game" "$wolf" run "$project/scenarios/crossing_game.yaml" --mode falcon -o "$work/crossing.h5"
expect_in "$work/stdout" "falcon: converged" "falcon summary"
expect_in "$work/stdout" "nash gap a:" "nash gap printed"
/usr/bin/python3 - "$work/crossing.h5" <<'PY' || failures=$((failures + 1))
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    assert f.attrs["mode"] == "falcon"
    assert f["solver/summary"].attrs["status"] == "converged"
    assert f["agents/a/plan/u"].shape == (20, 2)
    assert f["solver/shared_multipliers"].shape[0] > 0
    assert max(f["solver/shared_multipliers"][:]) > 0
print("ok: falcon records readable")
PY
expect_status 0 "a game scenario runs WOLF by default" "$wolf" run "$project/scenarios/crossing_game.yaml" \
  --set receding_horizon.horizon_s=5 --set receding_horizon.replan_interval_s=1 -o "$work/default.h5"
expect_in "$work/stdout" "(mode wolf)" "wolf summary"
expect_in "$work/stdout" "tube utilisation" "tube line in the summary"
expect_status 2 "tubes too fast for the knots" "$wolf" run "$project/scenarios/jamming.yaml" \
  --config "$project/configs/space_games.yaml" --set wolf.alpha_max_1_s=0.5 \
  --set wolf.alpha_initial_1_s=0.5 --set wolf.lambda_translation_1_s=0.5 \
  --set wolf.lambda_rotation_1_s=0.5 -o "$work/fast.h5"
expect_in "$work/stderr" "wolf.alpha_max_1_s: alpha_max_1_s * game.dt_s must not exceed 1" "tube error located"
expect_status 2 "falcon mode without a game" "$wolf" run "$demo" --mode falcon -o "$work/nogame.h5"
expect_in "$work/stderr" "formation_demo.yaml:15:1: game: --mode falcon, falcon-rh and wolf need a 'game' section" "mode error"
expect_status 2 "unknown mode" "$wolf" run "$demo" --mode wolfpack -o "$work/x.h5"

# Inputs: regular files of an input's size, one YAML document; --seed an
# unsigned 64-bit integer.
expect_status 2 "validate /dev/zero" "$wolf" validate /dev/zero
expect_in "$work/stderr" "not a regular file" "device input refused"
expect_status 2 "a directory as the config" "$wolf" validate "$demo" --config "$project/configs"
expect_in "$work/stderr" "not a regular file" "directory config refused"
printf 'name: two\n---\nfoo: [\n' >"$work/two.yaml"
expect_status 2 "a syntax error after a second document" "$wolf" validate "$work/two.yaml"
expect_in "$work/stderr" "two.yaml:4:1: YAML syntax error" "second document parsed"
printf 'name: two\n---\nname: three\n' >"$work/two_docs.yaml"
expect_status 2 "two documents" "$wolf" validate "$work/two_docs.yaml"
expect_in "$work/stderr" "a second YAML document" "second document refused"
expect_status 2 "an overflowing seed" "$wolf" run "$demo" --seed 99999999999999999999999 -o "$work/s.h5"
expect_in "$work/stderr" "--seed: expected an integer" "seed overflow refused"
expect_status 2 "a negative seed" "$wolf" run "$demo" --seed -1 -o "$work/s.h5"

# validate builds what run builds for its mode: errors run found only
# (a missing Hessian bound, replan intervals off the knots) are found there.
expect_status 2 "validate: WOLF without the detection budget's Hessian bound" "$wolf" validate \
  "$project/scenarios/jamming.yaml" --config "$project/configs/default.yaml"
hessian_line=$(grep -n '^  hessian_bounds:' "$project/configs/default.yaml" | cut -d: -f1)
expect_in "$work/stderr" \
  "default.yaml:$hessian_line:19: wolf.hessian_bounds.detection_budget: constraint" \
  "hessian bound error located"
grep -v '^config:' "$project/scenarios/jamming.yaml" >"$work/jamming_untuned.yaml"
expect_status 2 "validate: WOLF on the built-in config" "$wolf" validate "$work/jamming_untuned.yaml"
expect_in "$work/stderr" "built-in config (no --config): wolf.hessian_bounds.detection_budget" \
  "built-in config named"
expect_status 0 "validate: the same for falcon" "$wolf" validate \
  "$project/scenarios/jamming.yaml" --config "$project/configs/default.yaml" --mode falcon
expect_status 2 "validate: replan off the knots" "$wolf" validate \
  "$project/scenarios/jamming.yaml" --config "$project/configs/space_games.yaml" \
  --set receding_horizon.replan_interval_s=0.3
expect_in "$work/stderr" "--set[1]:1:36: receding_horizon.replan_interval_s: must be a whole number" \
  "interval error located"
# A scenario runs with the config it names (jamming.yaml: space_games.yaml,
# which has the detection budget's Hessian bound) unless --config says otherwise.
expect_status 0 "validate: the scenario's own config" "$wolf" validate \
  "$project/scenarios/jamming.yaml"
expect_status 2 "validate: a scenario naming a missing config" "$wolf" validate \
  "$project/scenarios/jamming.yaml" --set config=no_such.yaml
expect_in "$work/stderr" "--set[1]:1:8: config: no config file" "missing config located"
# The checks made when the game is built are located like the reader's.
expect_status 2 "validate: WOLF on linear agents" "$wolf" validate "$project/scenarios/lq_game.yaml" \
  --mode wolf
expect_in "$work/stderr" "lq_game.yaml:24:12: agents[0].model: --mode wolf tracks" "model located"
expect_status 2 "validate: WOLF on a double integrator without a bound" "$wolf" validate \
  "$project/scenarios/crossing_game.yaml" --mode wolf --set agents[0].accel_max_m_s2=0 \
  --set game.constraints[0].continuous_time=false
expect_in "$work/stderr" "--set[1]:1:26: agents[0].accel_max_m_s2: --mode wolf needs a control bound" \
  "control bound located"
# The depth between knots needs the relative acceleration bounded: one
# unbounded player (accel_max_m_s2 0) leaves no accumulator bound.
expect_status 2 "validate: a keep-out depth with an unbounded player" "$wolf" validate \
  "$project/scenarios/crossing_game.yaml" --mode falcon --set agents[0].accel_max_m_s2=0
expect_in "$work/stderr" "crossing_game.yaml:20:7: game.constraints[0]: game.continuous_time_depth_m needs both keep-out players' acceleration bounds" \
  "unbounded keep-out player located"
expect_status 2 "validate: a Hessian bound on a block no player has" "$wolf" validate \
  "$project/scenarios/jamming.yaml" --config "$project/configs/space_games.yaml" \
  --set 'wolf.hessian_bounds.detection_budget={other: 1, nobody.sigma_BN: 1}'
expect_in "$work/stderr" "--set[1]:1:66: wolf.hessian_bounds.detection_budget.nobody.sigma_BN: no player" \
  "hessian block located"
expect_status 2 "run: a disturbance as large as the control in WOLF" "$wolf" run \
  "$project/scenarios/crossing_game.yaml" --mode wolf \
  --set 'disturbance={fraction_of_control: 1, interval_s: 1}' -o "$work/d.h5"
expect_in "$work/stderr" "--set[1]:1:35: disturbance.fraction_of_control: the control uncertainty" \
  "disturbance fraction located"

# Resource bounds: a run beyond the config's limits is refused at validation.
expect_status 2 "validate: a duration of 1e308 s" "$wolf" validate "$demo" --set duration_s=1e308
expect_in "$work/stderr" "--set[1]:1:12: duration_s: 1e+308 s at output.dt_s" "duration limit"
expect_status 2 "run: output samples every microsecond" "$wolf" run "$demo" --set output.dt_s=1e-6 \
  -o "$work/us.h5"
expect_in "$work/stderr" "600000000 truth samples, more than limits.max_output_samples" \
  "sample limit"
[[ ! -e "$work/us.h5" ]] || { echo "FAIL: a refused run wrote a file"; failures=$((failures + 1)); }
expect_status 2 "validate: disturbance draws every microsecond" "$wolf" validate \
  "$project/scenarios/jamming.yaml" --config "$project/configs/space_games.yaml" \
  --set disturbance.interval_s=1e-6
expect_in "$work/stderr" "600000000 disturbance draws" "draw limit"
expect_status 0 "a config raises a limit" "$wolf" validate "$demo" --set output.dt_s=1e-4 \
  --set limits.max_output_samples=10000000

# A write that fails (file size limit: EFBIG, as a full disk gives ENOSPC) is
# a run failure with the reason, and leaves no file behind; HDF5 crashed at
# exit on a full disk when it wrote to the file itself.
expect_status 1 "a file size limit of 16 KiB" bash -c \
  "trap '' XFSZ; ulimit -f 16; exec \"\$0\" run \"\$1\" -o \"\$2\" --quiet" \
  "$wolf" "$demo" "$work/limited/x.h5"
expect_in "$work/stderr" "File too large" "write failure named"
[[ -z $(ls -A "$work/limited") ]] ||
  { echo "FAIL: a failed write left $(ls "$work/limited")"; failures=$((failures + 1)); }

# An empty mapping is an error, not a mapping of unread required keys (the
# battery's NaN state of charge; a zeroed initial state).
expect_status 2 "an empty battery" "$wolf" validate "$project/scenarios/sun_blocking.yaml" \
  --set game.sun_blocking.battery=
expect_in "$work/stderr" "game.sun_blocking.battery: is empty" "empty battery located"
expect_status 2 "an empty initial state" "$wolf" validate "$project/scenarios/jamming.yaml" \
  --set agents.target.initial_state=
expect_in "$work/stderr" "agents[0].initial_state: is empty" "empty state located"

# Output paths: only regular files are written; devices, pipes and
# directories are refused always, symbolic links and read-only files without
# --force; an empty -o is an error, not the current directory.
expect_status 2 "empty output path" "$wolf" run "$demo" -o ''
expect_in "$work/stderr" "output path is empty" "empty path named"
mkfifo "$work/pipe"
expect_status 2 "output onto a pipe" "$wolf" run "$demo" -o "$work/pipe"
expect_in "$work/stderr" "not a regular file" "pipe refused"
[[ -p "$work/pipe" ]] || { echo "FAIL: the pipe was replaced"; failures=$((failures + 1)); }
if [[ $(id -u) -eq 0 ]]; then
  mknod "$work/device" c 1 3  # a second /dev/null
  expect_status 2 "output onto a device node" "$wolf" run "$demo" -o "$work/device" --force
  [[ -c "$work/device" ]] || { echo "FAIL: the device node was replaced"; failures=$((failures + 1)); }
fi
echo "keep" >"$work/target.txt"
ln -s "$work/target.txt" "$work/link.h5"
expect_status 2 "output onto a symbolic link" "$wolf" run "$demo" -o "$work/link.h5"
expect_in "$work/stderr" "symbolic link" "link refused"
expect_status 0 "--force replaces the link" "$wolf" run "$demo" -o "$work/link.h5" --force --quiet
[[ -f "$work/link.h5" && ! -L "$work/link.h5" && $(cat "$work/target.txt") == keep ]] ||
  { echo "FAIL: --force should replace the link, not its target"; failures=$((failures + 1)); }
cp "$work/demo.h5" "$work/readonly.h5"
chmod a-w "$work/readonly.h5"
expect_status 2 "output onto a read-only file" "$wolf" run "$demo" -o "$work/readonly.h5"
expect_in "$work/stderr" "read-only" "read-only refused"
expect_status 0 "--force replaces a read-only file" "$wolf" run "$demo" -o "$work/readonly.h5" \
  --force --quiet

# Every script answers --help with its usage (its header) and exits 0,
# without running anything.
for script in "$project"/scripts/*.sh; do
  expect_status 0 "$(basename "$script") --help" bash "$script" --help
  expect_in "$work/stdout" "$(sed -n 2p "$script" | sed 's/^# //')" "$(basename "$script") usage"
done

if [[ $failures -ne 0 ]]; then
  echo "$failures CLI check(s) failed"
  exit 1
fi
echo "all CLI checks passed"
