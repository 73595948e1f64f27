#!/usr/bin/env bash
# What a secure fleet costs, for the security issue's note: the same load generator (fleet_load,
# real Cyclone DDS on loopback) in the same run, in plain mode and then with DDS Security
# (deploy/pki/seek-pki credentials, signed outcomes):
#   1. 32 simulated agents, each its own process (Cyclone holds one DDS identity per process, so
#      plain mode runs 32 processes too), RobotState at 100 Hz and an outcome every 0.1 s each,
#      into seek-aggregator on SQLite: acknowledgement latency p50 and p99 over all agents, and
#      seek-aggregator's CPU over the first agent's publishing window;
#   2. time to join: one agent starting alone, from creating its participant to its first
#      acknowledgement (discovery, in secure mode also the authentication handshake), median of
#      RUNS starts.
# It measures and asserts nothing.
#   tests/bench/security_figures.sh [BUILD_DIR] [SECONDS] [RUNS]
set -euo pipefail
build=${1:-build}
seconds=${2:-30}
runs=${3:-10}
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
echo "== making the fleet's PKI: an aggregator and $((agents + runs)) robots"
"$here/../../deploy/pki/seek-pki" init "$pki" --fleet security-figures >/dev/null
"$here/../../deploy/pki/seek-pki" aggregator "$pki" aggregator >/dev/null
for i in $(seq 0 $((agents - 1))); do "$here/../../deploy/pki/seek-pki" robot "$pki" "load-$i-0" >/dev/null; done
for i in $(seq 1 "$runs"); do "$here/../../deploy/pki/seek-pki" robot "$pki" "join-$i-0" >/dev/null; done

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

echo "== $agents agents, one process each, $seconds s; then $runs lone joins"
printf '%-8s %-10s %-10s %-10s %-16s %s\n' mode acked "p50 ms" "p99 ms" "aggregator CPU" "join median ms"
for mode in plain secure; do
  start_aggregator "$mode"
  loads=()
  for i in $(seq 0 $((agents - 1))); do
    members=() cpu=()
    [[ $mode == secure ]] && members=(--members "$pki/members")
    [[ $i == 0 ]] && cpu=(--aggregator-pid "$aggregator_pid")
    "$bin/fleet_load" --agents 1 --robot-prefix "load-$i-" --state-rate 100 --seconds "$seconds" \
      --outcome-period 0.1 --ack-timeout 60 --folder "$work/$mode-agents/$i" --fleet security-figures \
      --dds-config "$config" --latencies "$work/$mode-$i.latencies" "${members[@]}" "${cpu[@]}" \
      >"$work/$mode-load-$i.log" 2>&1 &
    loads+=($!)
  done
  for pid in "${loads[@]}"; do wait "$pid" || true; done
  acked=$(cat "$work/$mode"-*.latencies | wc -l)
  p50=$(cat "$work/$mode"-*.latencies | percentile 0.5)
  p99=$(cat "$work/$mode"-*.latencies | percentile 0.99)
  cpu=$(sed -n 's/^seek-aggregator CPU: \([0-9.]*\)%.*/\1/p' "$work/$mode-load-0.log")
  joins=()
  for i in $(seq 1 "$runs"); do
    members=()
    [[ $mode == secure ]] && members=(--members "$pki/members")
    out=$("$bin/fleet_load" --agents 1 --robot-prefix "join-$i-" --state-rate 10 --seconds 0.5 \
      --outcome-period 1 --ack-timeout 30 --folder "$work/$mode-join/$i" --fleet security-figures \
      --dds-config "$config" "${members[@]}" 2>&1 || true)
    joins+=("$(sed -n 's/^first acknowledgement: \([0-9.]*\) ms.*/\1/p' <<<"$out")")
  done
  join=$(printf '%s\n' "${joins[@]}" | awk 'NF' | sort -g | awk '{v[NR]=$1} END {print (NR ? v[int((NR+1)/2)] : "nan")}')
  printf '%-8s %-10s %-10s %-10s %-16s %s\n' "$mode" "$acked" "$p50" "$p99" "${cpu:-?}% of a core" "$join"
  kill "$aggregator_pid"; wait "$aggregator_pid" 2>/dev/null || true
done
