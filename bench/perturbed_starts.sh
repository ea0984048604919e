#!/usr/bin/env bash
# Two coopmmr binaries on N copies of one scenario whose object start is
# moved by up to +-D m in x and y (a fixed random draw), run side by side in
# real time and verified. One closed-loop run says little about a change to
# the controller or the solver: the path leaves the other binary's at the
# first differing solve, and from there luck decides (stop 39: paper_sim's
# own start doubled the solve mean of a 3-4 % faster solver, the ten moved
# starts did not). This prints each binary's verdicts and the spread of its
# per-run solve means, maxima and arrivals.
#   bash bench/perturbed_starts.sh SCENARIO.yaml BIN_A BIN_B [N] [D]
set -euo pipefail
scenario=$1
bin_a=$2
bin_b=$3
n=${4:-10}
spread=${5:-0.03}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 - "$scenario" "$work" "$n" "$spread" <<'PY'
import random, re, sys
path, work, n, spread = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
text = open(path).read()
start = re.search(r"^(\s*start:\s*\[)([^,\]]+),\s*([^,\]]+),(.*)$", text, re.M)
if not start:
    sys.exit(f"{path}: no object start line of the form 'start: [x, y, z, yaw]'")
rng = random.Random(39)
for i in range(n):
    x = float(start.group(2)) + rng.uniform(-spread, spread)
    y = float(start.group(3)) + rng.uniform(-spread, spread)
    line = f"{start.group(1)}{x:.4f}, {y:.4f},{start.group(4)}"
    open(f"{work}/start_{i}.yaml", "w").write(text[:start.start()] + line + text[start.end():])
PY
for i in $(seq 0 $((n - 1))); do
  for side in a b; do
    bin=$bin_a
    [ "$side" = b ] && bin=$bin_b
    (
      "$bin" run "$work/start_$i.yaml" -q --out "$work/$side/$i" > /dev/null 2>&1 || true
      if "$bin" verify "$work/start_$i.yaml" "$work/$side/$i" -q > /dev/null 2>&1; then echo yes; else echo no; fi > "$work/$side/$i.verified"
    ) &
  done
  wait
done
python3 - "$work" "$n" "$bin_a" "$bin_b" <<'PY'
import json, statistics, sys
work, n = sys.argv[1], int(sys.argv[2])
for side, name in (("a", sys.argv[3]), ("b", sys.argv[4])):
    means, maxima, arrivals, good = [], [], [], 0
    for i in range(n):
        s = json.load(open(f"{work}/{side}/{i}/summary.json"))
        verified = open(f"{work}/{side}/{i}.verified").read().strip() == "yes"
        good += s["status"] == "reached" and verified
        means.append(s["solve_time_s"]["mean"])
        maxima.append(s["solve_time_s"]["max"])
        if s["time_to_goal"] is not None:
            arrivals.append(s["time_to_goal"])
    print(f"{name}: {good} of {n} reached and verified; solve mean per run median {statistics.median(means):.3f} s "
          f"(mean {statistics.mean(means):.3f}, {min(means):.3f}-{max(means):.3f}); max per run median "
          f"{statistics.median(maxima):.2f} s; arrival median {statistics.median(arrivals) if arrivals else float('nan'):.2f} s")
PY
