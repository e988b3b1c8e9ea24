#!/usr/bin/env bash
# Side-by-side speed scene of issue 5 in YADE: particle-steps/s of its own bonded laws on one
# and two threads. 10,000 spheres, 29,601 bonds, 2,000 steps per run.
#   bash hosts/yade/bench/run.sh [LAWS...]     # default: cpm; also: cohfrict
#   REPEAT=3 bash hosts/yade/bench/run.sh cpm  # best of 3 runs per figure (a shared machine)
# Prints one RESULT line per run (with the load average after it) and a summary table of the best
# run per law and thread count: the figures depend on what else runs on the machine.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
yade_cmd="${YADE:-yade}"
steps="${STEPS:-2000}"
repeat="${REPEAT:-1}"
command -v "$yade_cmd" >/dev/null || { echo "run.sh: '$yade_cmd' not found (hosts/yade/install.sh)" >&2; exit 1; }
laws=("$@")
[ ${#laws[@]} -gt 0 ] || laws=(cpm)
echo "host: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg), yade $(dpkg-query -W -f='${Version}' yade 2>/dev/null || echo '?')"
summary=()
for law in "${laws[@]}"; do
    for j in 1 2; do
        best=0
        for _ in $(seq "$repeat"); do
            line="$("$yade_cmd" -n -j"$j" -x "$here/tension_layer.py" "$law" "$steps" 2>&1 | grep '^RESULT' || true)"
            [ -n "$line" ] || { echo "run.sh: no result for $law -j$j" >&2; exit 1; }
            echo "$line load=$(cut -d' ' -f1 /proc/loadavg)"
            rate="$(echo "$line" | sed -E 's/.*particle_steps_per_s=([^ ]+).*/\1/')"
            best="$(awk -v a="$best" -v b="$rate" 'BEGIN{print (b > a ? b : a)}')"
        done
        summary+=("$(printf '%-9s -j%d  %8.3f M particle-steps/s (best of %d)' "$law" "$j" "$(awk -v r="$best" 'BEGIN{print r/1e6}')" "$repeat")")
    done
done
printf '%s\n' "${summary[@]}"
