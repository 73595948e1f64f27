#!/usr/bin/env bash
# seek as a multi-host fleet on one machine: two planner hosts, an aggregator host and two robot
# cells, each a network namespace with its own address on one switch (deploy/netns/seek-netns).
# For DDS discovery by multicast (deploy/cyclonedds/lan.xml, as shipped) and then by unicast peers,
# a campaign runs on every cell, with plans over gRPC from the planner hosts and outcomes over
# DDS to the aggregator host. The cells find the planners by one name resolving to both hosts
# (as a headless Service does) in the first mode, by a list of both in the second. Passes when
# the aggregate holds exactly the journals' outcomes, each once, every outcome was acknowledged
# back to its cell, and both planner hosts served plans.
#
#   netns_fleet_test.sh BUILD_DIR SOURCE_DIR    (root; exit 77, a skip, where namespaces cannot be made)
set -euo pipefail
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)
bin=$build/bin
netns=$source/deploy/netns/seek-netns
prefix=st$$
prefix=${prefix:0:8}
work=$build/test-scratch/netns_fleet
rm -rf "$work"
mkdir -p "$work"

children=()
cleanup() {
  for pid in "${children[@]}"; do kill "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  "$netns" down --prefix "$prefix" || true
}
trap cleanup EXIT
fail() {
  echo "netns fleet: FAILED: $1" >&2
  for log in "$work"/*/*.log; do echo "--- $log (tail)"; tail -n 15 "$log"; done >&2
  exit 1
}

status=0
"$netns" up --prefix "$prefix" planner1 planner2 aggregator cell1 cell2 >"$work/hosts.txt" || status=$?
if ((status == 77)); then
  echo "netns fleet: SKIPPED: network namespaces cannot be made here (needs root and ip netns)"
  exit 77
fi
((status == 0)) || fail "seek-netns up failed ($status)"
on() { local host=$1; shift; "$netns" exec --prefix "$prefix" "$host" "$@"; }
# spawn HOST LOG COMMAND...: in the background, the command itself a child of this shell (seek-netns
# and ip netns exec both exec), so killing it at the end kills the program.
spawn() {
  local host=$1 log=$2
  shift 2
  "$netns" exec --prefix "$prefix" "$host" "$@" >"$log" 2>&1 &
  children+=($!)
}
address() { "$netns" address --prefix "$prefix" "$1"; }
# One name for both planner hosts, as a headless Service's DNS name is.
for cell in cell1 cell2; do
  for host in planner1 planner2; do echo "$(address $host) seek-planner"; done >>"/etc/netns/$prefix-$cell/hosts"
done
aggregator=$(address aggregator):50052
skill=$source/tests/fixtures/skills/example_skill.json
trials=2

# The config for each mode: multicast as shipped for a cell LAN; unicast with the aggregator as
# the one peer a cell lists (it learns each cell's locators from the cell's own announcements).
unicast_config() {
  cat <<XML
<CycloneDDS xmlns="https://cdds.io/config"><Domain Id="any">
  <General><Interfaces><NetworkInterface name="eth0"/></Interfaces>
    <AllowMulticast>false</AllowMulticast></General>
  <Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
    <Peers><Peer Address="$1"/></Peers></Discovery>
</Domain></CycloneDDS>
XML
}

run_mode() {
  local mode=$1 dir=$work/$1 fleet=netns-$1-$$
  mkdir -p "$dir"
  local cell_config aggregator_config
  if [[ $mode == multicast ]]; then
    cell_config=$source/deploy/cyclonedds/lan.xml
    aggregator_config=$cell_config
  else
    unicast_config "$(address aggregator)" >"$dir/cell.xml"
    unicast_config "127.0.0.1" >"$dir/aggregator.xml"
    cell_config=$dir/cell.xml
    aggregator_config=$dir/aggregator.xml
  fi
  local planners=dns:///seek-planner:50051
  [[ $mode == unicast ]] && planners=planner1:50051,planner2:50051
  for host in planner1 planner2; do
    spawn "$host" "$dir/$host.log" "$bin/seek-planner" --listen "$(address $host):50051" --metrics off
  done
  spawn aggregator "$dir/aggregator.log" "$bin/seek-aggregator" --listen "$aggregator" --metrics off \
    --db "$dir/aggregate.db" --fleet "$fleet" --dds-config "$aggregator_config"
  for host in planner1 planner2 aggregator; do
    local service=seek.v1.Planner target=$host:50051
    [[ $host == aggregator ]] && service=seek.v1.Aggregator target=$aggregator
    for _ in $(seq 100); do
      on cell1 "$bin/seekctl" health --server "$target" --service "$service" --timeout 1 >/dev/null 2>&1 && break
      sleep 0.1
    done
    on cell1 "$bin/seekctl" health --server "$target" --service "$service" --timeout 2 >/dev/null \
      || fail "$mode: the $host host is not serving at $target, seen from cell1"
  done
  local agents=()
  for cell in cell1 cell2; do
    local port=$((30000 + RANDOM % 20000))
    # The FRI link stays inside the cell, as a KRC's cable to its own PC does.
    spawn "$cell" "$dir/$cell-sim.log" "$bin/seek-sim" --remote "127.0.0.1:$port" --trials "$trials" \
      --start-centre 0,0.004 --start-radius 0.002 -o "$dir/$cell-sim"
    spawn "$cell" "$dir/$cell-agent.log" "$bin/seek-agent" --robot-id "$cell" \
      --fri-listen "127.0.0.1:$port" --planner "$planners" --skill "$skill" --samples 200 \
      --journal "$dir/$cell.journal" --fleet "$fleet" --dds-config "$cell_config"
    agents+=("${children[-1]}")
  done
  for pid in "${agents[@]}"; do wait "$pid" || fail "$mode: a seek-agent failed"; done

  # Every journalled outcome is in the aggregate once, and nothing else is.
  cat "$dir"/cell*.journal | grep '"outcome"' | grep -o '"trial_id":"[^"]*"' | sort >"$dir/journalled.txt"
  [[ $(wc -l <"$dir/journalled.txt") -eq $((2 * trials)) ]] || fail "$mode: the journals hold $(wc -l <"$dir/journalled.txt") outcomes, not $((2 * trials))"
  for _ in $(seq 100); do
    on cell2 "$bin/seekctl" trials --server "$aggregator" --format json -n 1000 \
      | grep -o '"trial_id": *"[^"]*"' | tr -d ' ' | sort >"$dir/stored.txt" || true
    cmp -s "$dir/journalled.txt" "$dir/stored.txt" && break
    sleep 0.2
  done
  diff "$dir/journalled.txt" "$dir/stored.txt" >&2 || fail "$mode: the aggregate is not the journals (above: < journal only, > aggregate only)"
  for cell in cell1 cell2; do
    local acked
    acked=$(sort -u "$dir/$cell.journal.acked" 2>/dev/null | wc -l)
    [[ $acked -ge $trials ]] || fail "$mode: $cell has $acked of its $trials outcomes acknowledged"
  done
  local served=()
  for host in planner1 planner2; do
    served+=("$(grep -c 'method=PlanSearch status=OK' "$dir/$host.log" || true)")
  done
  ((served[0] > 0 && served[1] > 0)) || fail "$mode: the planner hosts served ${served[0]} and ${served[1]} plans; the cells should balance over both ($planners)"
  echo "netns fleet: $mode: $((2 * trials)) outcomes from 2 cells stored once each and acknowledged; plans from $planners: ${served[0]} and ${served[1]}"
  for pid in "${children[@]}"; do kill "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  children=()
}

run_mode multicast
run_mode unicast
echo "netns fleet: passed"
