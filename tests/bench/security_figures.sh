#!/usr/bin/env bash
# What a secure fleet costs, for the security issue's note: the same load generator (fleet_load,
# real Cyclone DDS on loopback) in the same run, in plain mode and then with DDS Security
# (deploy/pki/seek-pki credentials, signed outcomes). Cyclone holds one DDS identity per
# process, so each simulated agent is its own process, in plain mode too:
#   1. joining at once: 32 agents started together, each from creating its participant to its
#      first acknowledgement (discovery; in secure mode also the authentication handshakes,
#      one per pair of participants that discover each other): median and slowest;
#   2. a joined fleet: 32 agents after a warm-up of WARMUP s, RobotState at 100 Hz and an
#      outcome every 0.1 s each, for SECONDS, into seek-aggregator on SQLite: acknowledgement
#      latency p50 and p99 over all agents, seek-aggregator's CPU over the first agent's window;
#   3. joining alone: one agent joining a running fleet, median of RUNS starts.
# It measures and asserts nothing.
#   tests/bench/security_figures.sh [BUILD_DIR] [SECONDS] [RUNS] [WARMUP]
set -euo pipefail
build=${1:-build}
seconds=${2:-30}
runs=${3:-10}
warmup=${4:-60}
bin="$build/bin"
here="$(cd "$(dirname "$0")" && pwd)"
config="$here/../../deploy/cyclonedds/loopback.xml"
agents=32
work=$(mktemp -d /tmp/seek-security-figures-XXXXXX)
children=()
cleanup() {
  for pid in "${children[@]}"; do kill "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

pki="$work/pki"
echo "== making the fleet's PKI: an aggregator and $((2 * agents + runs)) robots"
"$here/../../deploy/pki/seek-pki" init "$pki" --fleet security-figures >/dev/null
"$here/../../deploy/pki/seek-pki" aggregator "$pki" aggregator >/dev/null
for i in $(seq 0 $((agents - 1))); do
  for phase in join steady; do "$here/../../deploy/pki/seek-pki" robot "$pki" "$phase-$i-0" >/dev/null; done
done
for i in $(seq 1 "$runs"); do "$here/../../deploy/pki/seek-pki" robot "$pki" "lone-$i-0" >/dev/null; done

# Starts seek-aggregator for mode $1 (plain or secure); sets aggregator_pid.
start_aggregator() {
  local log="$work/aggregator-$1.log" secure=()
  [[ $1 == secure ]] && secure=(--fleet-credentials "$pki/members/aggregator")
  "$bin/seek-aggregator" --listen 127.0.0.1:0 --metrics off --db "$work/trials-$1.db" \
    --fleet security-figures --dds-config "$config" --log-level warn "${secure[@]}" >"$log" 2>&1 &
  aggregator_pid=$!
  children+=($aggregator_pid)
  for _ in $(seq 200); do [[ -s "$work/trials-$1.db" ]] && break; sleep 0.05; done
  sleep 1
}

percentile() { # $1: fraction; stdin: numbers
  sort -g | awk -v q="$1" '{v[NR]=$1} END {i=int(q*NR+0.999999); if(i<1)i=1; if(NR==0){print "nan"} else printf "%.1f", v[i]*1000}'
}

median() { sort -g | awk 'NF {v[++n]=$1} END {print (n ? v[int((n+1)/2)] : "nan")}'; }

# launch MODE PHASE WARMUP SECONDS PERIOD: the 32 agents, each its own fleet_load; waits for them.
launch() {
  local mode=$1 phase=$2 loads=() members=() cpu=()
  [[ $mode == secure ]] && members=(--members "$pki/members")
  for i in $(seq 0 $((agents - 1))); do
    cpu=()
    [[ $i == 0 ]] && cpu=(--aggregator-pid "$aggregator_pid")
    "$bin/fleet_load" --agents 1 --robot-prefix "$phase-$i-" --state-rate 100 --warmup "$3" \
      --seconds "$4" --outcome-period "$5" --ack-timeout 90 --folder "$work/$mode-$phase/$i" \
      --fleet security-figures --dds-config "$config" --latencies "$work/$mode-$phase-$i.latencies" \
      "${members[@]}" "${cpu[@]}" >"$work/$mode-$phase-$i.log" 2>&1 &
    loads+=($!)
  done
  for pid in "${loads[@]}"; do wait "$pid" || true; done
}

echo "== $agents agents, one process each: joining at once, then joined ($warmup s warm-up, $seconds s); $runs lone joins"
printf '%-7s | %-13s %-13s | %-7s %-8s %-8s %-15s | %s\n' mode "join median" "join slowest" acked "p50 ms" "p99 ms" "aggregator CPU" "lone join median"
for mode in plain secure; do
  start_aggregator "$mode"
  launch "$mode" join 0 5 0.5
  at_once=$(cat "$work/$mode"-join-*.log | sed -n 's/^first acknowledgement: \([0-9.]*\) ms.*/\1/p')
  join_median=$(median <<<"$at_once")
  join_slowest=$(sort -g <<<"$at_once" | tail -1)
  launch "$mode" steady "$warmup" "$seconds" 0.1
  acked=$(cat "$work/$mode"-steady-*.latencies | wc -l)
  p50=$(cat "$work/$mode"-steady-*.latencies | percentile 0.5)
  p99=$(cat "$work/$mode"-steady-*.latencies | percentile 0.99)
  cpu=$(sed -n 's/^seek-aggregator CPU: \([0-9.]*\)%.*/\1/p' "$work/$mode-steady-0.log")
  joins=()
  for i in $(seq 1 "$runs"); do
    members=()
    [[ $mode == secure ]] && members=(--members "$pki/members")
    out=$("$bin/fleet_load" --agents 1 --robot-prefix "lone-$i-" --state-rate 10 --seconds 0.5 \
      --outcome-period 1 --ack-timeout 30 --folder "$work/$mode-lone/$i" --fleet security-figures \
      --dds-config "$config" "${members[@]}" 2>&1 || true)
    joins+=("$(sed -n 's/^first acknowledgement: \([0-9.]*\) ms.*/\1/p' <<<"$out")")
  done
  lone=$(printf '%s\n' "${joins[@]}" | median)
  printf '%-7s | %-13s %-13s | %-7s %-8s %-8s %-15s | %s\n' "$mode" "$join_median ms" "$join_slowest ms" \
    "$acked" "$p50" "$p99" "${cpu:-?}%" "$lone ms"
  kill "$aggregator_pid"; wait "$aggregator_pid" 2>/dev/null || true
done
