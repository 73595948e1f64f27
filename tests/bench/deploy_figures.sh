#!/usr/bin/env bash
# The deployment's figures on this machine (root): plans per second through one planner replica
# against two (each replica pinned to its own core, standing for a host), and outcome
# acknowledgement latency with 32 simulated agents on loopback against across network
# namespaces (deploy/netns/seek-netns). It measures; it asserts nothing.
#
#   tests/bench/deploy_figures.sh [BUILD_DIR] [SECONDS]      (default build, 30 s per run)
set -euo pipefail
source=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$source/build}" && pwd)
seconds=${2:-30}
bin=$build/bin
netns=$source/deploy/netns/seek-netns
work=$(mktemp -d)
prefix=fig$$
prefix=${prefix:0:8}
children=()
cleanup() {
  for pid in "${children[@]}"; do kill "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  "$netns" down --prefix "$prefix" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
skill=$source/tests/fixtures/skills/example_skill.json

planner_on_core() {  # planner_on_core CORE PORT
  taskset -c "$1" "$bin/seek-planner" --listen "127.0.0.1:$2" --metrics off >"$work/planner-$2.log" 2>&1 &
  children+=($!)
  for _ in $(seq 100); do "$bin/seekctl" health --server "127.0.0.1:$2" --timeout 1 >/dev/null 2>&1 && return; sleep 0.1; done
  echo "seek-planner on 127.0.0.1:$2 did not start" >&2
  exit 1
}
stop_children() {
  for pid in "${children[@]}"; do kill "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  children=()
}

echo "== plans per second: one replica (core 0) against two (cores 0 and 1), 16 calls in flight, $seconds s"
planner_on_core 0 50061
"$bin/planner_load" --server 127.0.0.1:50061 --skill "$skill" --concurrency 16 --seconds "$seconds" \
  --in-process-seconds 2 | grep -E "plans/s,|latency|replica"
stop_children
planner_on_core 0 50061
planner_on_core 1 50062
"$bin/planner_load" --server 127.0.0.1:50061,127.0.0.1:50062 --skill "$skill" --concurrency 16 \
  --seconds "$seconds" --in-process-seconds 2 | grep -E "plans/s,|latency|replica"
stop_children

echo
echo "== outcome acknowledgement latency, 32 agents, an outcome each per second, $seconds s"
ack_run() {  # ack_run NAME AGGREGATOR_PREFIX LOAD_PREFIX LISTEN CONFIG
  local name=$1 listen=$4 config=$5
  read -r -a on_aggregator <<<"$2"
  read -r -a on_load <<<"$3"
  "${on_aggregator[@]}" "$bin/seek-aggregator" --listen "$listen" --metrics off --db "$work/$name.db" \
    --fleet "fig-$name-$$" --dds-config "$config" >"$work/$name-aggregator.log" 2>&1 &
  children+=($!)
  sleep 1
  echo "-- $name"
  "${on_load[@]}" "$bin/fleet_load" --agents 32 --state-rate 50 --seconds "$seconds" --outcome-period 1 \
    --folder "$work/$name-load" --fleet "fig-$name-$$" --dds-config "$config" --aggregator "$listen" \
    | grep -iE "latency|lost|outcomes"
  stop_children
}
ack_run loopback "" "" 127.0.0.1:50072 "$source/deploy/cyclonedds/loopback.xml"
"$netns" up --prefix "$prefix" aggregator cell >/dev/null
ack_run namespaces "$netns exec --prefix $prefix aggregator" "$netns exec --prefix $prefix cell" \
  "$("$netns" address --prefix "$prefix" aggregator):50072" "$source/deploy/cyclonedds/lan.xml"
