#!/usr/bin/env bash
# diffbot-sim as a user meets it: every bad input is one line on stderr naming the flag or key and its valid
# range, with exit status 2 (never an abort); a run whose controller never drove says so and exits 3.
# Usage: sim_cli_test.sh <diffbot-sim> <campaign file> <work dir>
set -u
sim=$1
campaign=$2
work=$3
mkdir -p "$work"
failures=0

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# rejects <description> <stderr regex> -- args...: exit 2, exactly one stderr line, matching the regex.
rejects() {
  local what=$1 want=$2
  shift 3
  local err status
  err=$("$sim" "$@" 2>&1 >/dev/null)
  status=$?
  if [ "$status" -ne 2 ]; then
    fail "$what: exit status $status, expected 2 ($err)"
  elif [ "$(printf '%s\n' "$err" | wc -l)" -ne 1 ]; then
    fail "$what: expected one line on stderr, got: $err"
  elif ! printf '%s\n' "$err" | grep -Eq -- "$want"; then
    fail "$what: '$err' does not match '$want'"
  else
    echo "ok: $what: $err"
  fi
}

rejects "absurd duration" 'duration = 1e12 .*\(0, 1e6\] s' -- --duration 1e12
rejects "probability above one" 'bus\.loss = 1\.5 .*\[0, 1\]' -- --set bus.loss=1.5
rejects "negative seed" '--seed = -1 .*\[0, 18446744073709551615\]' -- --seed -1
rejects "fractional seed" '--seed' -- --seed 1.5
rejects "too many substeps" 'plant\.substeps = 100000000 .*\[1, 10000\]' -- --set plant.substeps=100000000
rejects "unknown key" "no.such.key" -- --set no.such.key=1
rejects "bad number" 'plant\.Ra' -- --set plant.Ra=abc
rejects "canlog without the bus" '--canlog needs --bus virtual' -- --canlog "$work/x.log"

# Output folders, repeated keys and run counts that used to abort or be taken silently.
printf 'x\n' >"$work/a_file"
rejects "figures folder is a file" "--figures '.*/a_file' is a file: it must name a folder" -- \
  --references truth --duration 0.1 --figures "$work/a_file"
printf 'T: 0.01\nT: 0.02\n' >"$work/twice.yaml"
rejects "scenario key twice" "twice\.yaml:2: key 'T' given twice \(first on line 1\)" -- --scenario "$work/twice.yaml"
printf 'plant:\n  Ra: 2.5\n  La: 0.048\n  Ra: 3\n' >"$work/twice_nested.yaml"
rejects "nested scenario key twice" "twice_nested\.yaml:4: key 'plant\.Ra' given twice \(first on line 2\)" -- \
  --scenario "$work/twice_nested.yaml"
printf 'plant.Ra: 2.5\nplant:\n  Ra: 3\n' >"$work/twice_dotted.yaml"
rejects "dotted and nested key" "twice_dotted\.yaml: key 'plant\.Ra' given twice" -- --scenario "$work/twice_dotted.yaml"
printf 'campaign:\n  n: 3\n  n: 4\n' >"$work/twice_campaign.yaml"
rejects "campaign key twice" "twice_campaign\.yaml:3: key 'campaign\.n' given twice \(first on line 2\)" -- \
  --campaign "$work/twice_campaign.yaml"
rejects "zero campaign runs" '--runs = 0 is out of range: an integer in \[1, 1000000\]' -- --campaign "$campaign" --runs 0
rejects "fractional campaign runs" '--runs = 2\.5 is not a decimal integer' -- --campaign "$campaign" --runs 2.5
rejects "runs without a campaign" '--runs needs --campaign' -- --runs 5
printf 'schema: 1\nrobot:\n  r: 0.1\n  R: 0.2\n  u_max: 12\n  mc: -3\n' >"$work/negative_mass.yaml"
rejects "robot profile with a negative mass" "negative_mass\.yaml:6: robot\.mc = -3 is out of range: the body mass in \[0\.1, 2000\] kg" -- \
  --robot "$work/negative_mass.yaml"
rejects "plant profile not found" "robot profile '.*/nowhere\.yaml' not found" -- --plant "$work/nowhere.yaml"
rejects "empty zoo" '--zoo = 0 is out of range: an integer in \[1, 100000\]' -- --zoo 0
rejects "plant too stiff to simulate" "the plant's fastest mode .* needs more than 10000 integration steps per T = 0\.01 s: it cannot be simulated" -- \
  --set plant.La=1e-8

# A run whose controller is never enabled (every frame lost) reports it and exits 3.
out=$("$sim" --bus virtual --set bus.loss=1 --references truth --duration 1 --json "$work/never.json" 2>"$work/never.err")
status=$?
if [ "$status" -ne 3 ]; then
  fail "never enabled: exit status $status, expected 3"
elif ! printf '%s\n' "$out" | grep -q 'outcome: never_enabled'; then
  fail "never enabled: the summary does not say so: $out"
elif ! grep -q '"outcome": "never_enabled"' "$work/never.json"; then
  fail "never enabled: no outcome key in the JSON"
else
  echo "ok: never enabled: exit 3, outcome in the summary and the JSON"
fi

# A run that drives to the end: exit 0, outcome completed.
if "$sim" --references truth --duration 2 --quiet --json "$work/ok.json" && grep -q '"outcome": "completed"' "$work/ok.json"; then
  echo "ok: completed run"
else
  fail "completed run: exit status or outcome wrong"
fi

# A run that ends stopped (the reference stream dies and never comes back): exit 3.
"$sim" --bus virtual --references truth --duration 2 --set bus.reference_stop_at=1 --quiet --json "$work/stop.json" 2>/dev/null
status=$?
if [ "$status" -eq 3 ] && grep -q '"outcome": "stopped"' "$work/stop.json"; then
  echo "ok: stopped run: exit 3"
else
  fail "stopped run: exit status $status or outcome wrong"
fi

# A small zoo: the table, every run in the JSON with its outcome and why it failed, the CSV.
out=$("$sim" --zoo 2 --seed 3 --set duration=5 --json "$work/zoo.json" --csv "$work/zoo.csv" 2>/dev/null)
if printf '%s\n' "$out" | grep -q '^zoo: 2 robots, seed 3' && grep -q '"outcome"' "$work/zoo.json" &&
  grep -q '"why"' "$work/zoo.json" && [ "$(wc -l <"$work/zoo.csv")" -eq 37 ]; then
  echo "ok: zoo"
else
  fail "zoo: $(printf '%s\n' "$out" | head -1), $(wc -l <"$work/zoo.csv" 2>/dev/null) CSV lines"
fi

# --seed reaches the campaign.
out=$("$sim" --campaign "$campaign" --runs 1 --seed 77 --set duration=1 2>/dev/null)
if printf '%s\n' "$out" | grep -q 'seed 77'; then
  echo "ok: campaign seed"
else
  fail "campaign seed: the summary does not say seed 77: $(printf '%s\n' "$out" | head -1)"
fi

# --list-keys prints the shortest text that reads back to the same number.
out=$("$sim" --list-keys)
if printf '%s\n' "$out" | grep -qx 'goal = \[3.8, -0.8, 0\]'; then
  echo "ok: list-keys numbers"
else
  fail "list-keys: $(printf '%s\n' "$out" | grep '^goal')"
fi

[ "$failures" -eq 0 ] || { echo "$failures check(s) failed"; exit 1; }
echo "all checks passed"
