# Shared by seek-demo and seek-experiment (sourced): seek's processes on loopback, each
# stopped when the script ends however it ends. Set seek_name, seek_bin and seek_logs first.

seek_children=()
# Set by seek_secure_fleet: each program's TLS and fleet-credential flags (empty: plaintext, a
# plain fleet).
seek_planner_tls=() seek_aggregator_tls=() seek_client_tls=() seek_agent_tls=()
# The fleet is named after this run, so two demos on one machine do not count each other's trials.
seek_fleet="demo-$$"
seek_sim_prefix=()  # a command to run seek-sim under (taskset), set by a script
seek_cleanup() {
  for pid in "${seek_children[@]}"; do kill "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap seek_cleanup EXIT

seek_fail() {
  echo "$seek_name: $1" >&2
  echo "$seek_name: the logs are in $seek_logs/" >&2
  exit 1
}

# The end of a log on one line: an error and its advice ("Run with --help ...").
seek_last_words() { tail -2 "$1" | tr '\n' ' '; }

seek_step() { printf '\n== %s\n' "$1"; }

seek_require_binaries() {
  for program in seek-planner seek-aggregator seek-sim seek-agent seekctl; do
    [[ -x "$seek_bin/$program" ]] || { echo "$seek_name: $seek_bin/$program is missing; build first (./run demo does)" >&2; exit 2; }
  done
}

# A UDP port for FRI, at random above the well-known ones; a taken one fails loudly at bind.
seek_fri_port() { echo $((20000 + RANDOM % 30000)); }

# Starts seek-planner on a free port; sets seek_planner_address.
seek_start_planner() {
  "$seek_bin/seek-planner" --listen 127.0.0.1:0 --metrics off "${seek_planner_tls[@]}" >"$seek_logs/planner.log" 2>&1 &
  seek_children+=($!)
  seek_planner_address=""
  for _ in $(seq 100); do
    seek_planner_address=$(sed -n 's/.*seek-planner listening on \([0-9.:]*\) .*/\1/p' "$seek_logs/planner.log")
    [[ -n "$seek_planner_address" ]] && break
    sleep 0.05
  done
  [[ -n "$seek_planner_address" ]] || seek_fail "seek-planner did not start"
  "$seek_bin/seekctl" health --server "$seek_planner_address" "${seek_client_tls[@]}" >/dev/null ||
    seek_fail "seek-planner is not serving"
}

# seek_teach NAME DEMO_FOLDER SIM_ARGS...: a teaching campaign over FRI (seek-sim --teach)
# recorded by seek-agent --record into DEMO_FOLDER.
# seek-aggregator on loopback DDS (deploy/cyclonedds/loopback.xml) with its store in $1, in
# fleet $seek_fleet.
seek_start_aggregator() {
  local db="$1" traces=()
  [[ -n "${2:-}" ]] && traces=(--traces "$2")
  seek_dds_config="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../deploy/cyclonedds" && pwd)/loopback.xml"
  "$seek_bin/seek-aggregator" --listen 127.0.0.1:0 --metrics off --db "$db" --fleet "$seek_fleet" \
    --dds-config "$seek_dds_config" --http 127.0.0.1:0 "${traces[@]}" "${seek_aggregator_tls[@]}" \
    >"$seek_logs/aggregator.log" 2>&1 &
  seek_children+=($!)
  seek_aggregator_address=""
  for _ in $(seq 100); do
    seek_aggregator_address=$(sed -n 's/.*seek-aggregator listening on \([0-9.:]*\);.*/\1/p' "$seek_logs/aggregator.log")
    [[ -n "$seek_aggregator_address" ]] && break
    sleep 0.05
  done
  [[ -n "$seek_aggregator_address" ]] || seek_fail "seek-aggregator did not start"
  seek_dashboard_address=$(sed -n 's|.*dashboard on http://\([0-9.:]*\)/.*|\1|p' "$seek_logs/aggregator.log")
}

# Waits until seek-aggregator holds as many trials as the journal $1 has outcomes.
seek_await_aggregate() {
  local journal="$1" want have=0
  want=$(grep -c '"outcome"' "$journal" || true)
  for _ in $(seq 200); do
    have=$("$seek_bin/seekctl" stats --server "$seek_aggregator_address" --format json "${seek_client_tls[@]}" \
      | sed -n 's/^ *"trials": *\([0-9]*\).*/\1/p' | tail -1)
    [[ "${have:-0}" -ge "$want" ]] && return 0
    sleep 0.1
  done
  seek_fail "seek-aggregator holds ${have:-0} of the $want journalled outcomes"
}

seek_teach() {
  local name="$1" folder="$2"
  shift 2
  local port
  port=$(seek_fri_port)
  "$seek_bin/seek-sim" --teach --remote "127.0.0.1:$port" "$@" >"$seek_logs/$name-sim.log" 2>&1 &
  local sim=$!
  seek_children+=($sim)
  "$seek_bin/seek-agent" --record "$folder" --fri-listen "127.0.0.1:$port" --robot-id teacher \
    --journal "$folder/teaching.journal" >"$seek_logs/$name-agent.log" 2>&1 &
  local agent=$!
  seek_children+=($agent)
  # A simulator that fails leaves the agent waiting for a controller: stop it, and say why.
  wait "$sim" || {
    kill "$agent" 2>/dev/null
    seek_fail "seek-sim (teaching $name) failed: $(seek_last_words "$seek_logs/$name-sim.log")"
  }
  wait "$agent" || seek_fail "seek-agent (recording $name) failed (see $seek_logs/$name-agent.log)"
  ls "$folder"/*.csv >/dev/null 2>&1 || seek_fail "no demonstration was recorded for $name"
}

# seek_verify JOURNAL TRUTH... [-- VERIFY_ARGS]: the two witnesses of every trial agree
# (seekctl verify), or the run fails naming the trials that do not; prints the table.
seek_verify() {
  local journal="$1"
  shift
  local truths=() extra=()
  while [[ $# -gt 0 && "$1" != "--" ]]; do truths+=(--truth "$1"); shift; done
  [[ $# -gt 0 ]] && shift
  extra=("$@")
  "$seek_bin/seekctl" verify --journal "$journal" "${truths[@]}" "${extra[@]}" \
    || seek_fail "the journal $journal and the simulator's truth disagree (above); nothing from this run is a result"
}

# seek_demonstrations_seated SIM_OUTPUT: how many of a teaching campaign's demonstrations
# ended seated (the paper discarded those that did not); prints "seated of total".
seek_demonstrations_seated() {
  local truth="$1/truth.jsonl"
  echo "$(grep -c '"inserted":true' "$truth" || true) $(grep -c '"trial"' "$truth" || true)"
}

# seek_campaign NAME SIM_ARGS... -- AGENT_ARGS...: a campaign, seek-sim against seek-agent with
# plans from seek-planner; the simulator's line per trial is the progress.
seek_campaign() {
  local name="$1"
  shift
  local sim_args=() agent_args=()
  while [[ $# -gt 0 && "$1" != "--" ]]; do sim_args+=("$1"); shift; done
  [[ $# -gt 0 ]] && shift
  agent_args=("$@")
  local port
  port=$(seek_fri_port)
  mkdir -p "$(dirname "$seek_logs/$name")"
  # The simulator's own status ($! is seek-sim, not the filter of its lines).
  "${seek_sim_prefix[@]}" "$seek_bin/seek-sim" --remote "127.0.0.1:$port" "${sim_args[@]}" \
    > >(tee "$seek_logs/$name-sim.log" | grep --line-buffered '^trial' | sed -u "s|^|  $name: |") 2>&1 &
  local sim=$!
  seek_children+=($sim)
  "$seek_bin/seek-agent" --fri-listen "127.0.0.1:$port" --planner "$seek_planner_address" --fri-spin 200 "${agent_args[@]}" \
    "${seek_agent_tls[@]}" >"$seek_logs/$name-agent.log" 2>&1 &
  local agent=$!
  seek_children+=($agent)
  # Whichever ends first: either one failing leaves the other waiting for it (an agent for a
  # controller, a controller for its remote), so it is stopped and the run says why.
  local finished status=0
  wait -n -p finished "$sim" "$agent" || status=$?
  if [[ "$finished" == "$sim" ]]; then
    ((status == 0)) || { kill "$agent" 2>/dev/null; seek_fail "seek-sim ($name) failed: $(seek_last_words "$seek_logs/$name-sim.log")"; }
    wait "$agent" || seek_fail "seek-agent ($name) failed (see $seek_logs/$name-agent.log)"
  else
    ((status == 0)) || seek_fail "seek-agent ($name) failed (see $seek_logs/$name-agent.log)"
    wait "$sim" || seek_fail "seek-sim ($name) failed: $(seek_last_words "$seek_logs/$name-sim.log")"
  fi
}

# seek_secure_fleet PKI_DIR: the fleet's PKI made with deploy/pki/seek-pki (a planner and an
# aggregator certificate, the robot robot-1, the operator running seekctl) and an access list;
# sets every program's flags so that each link is authenticated: gRPC over mTLS with the
# access list, DDS with the fleet's credentials, each outcome signed by robot-1.
seek_secure_fleet() {
  local pki="$1" pki_tool
  pki_tool="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../deploy/pki" && pwd)/seek-pki"
  "$pki_tool" init "$pki" --fleet "$seek_fleet" >"$seek_logs/pki.log" 2>&1 || seek_fail "seek-pki init failed"
  for member in server:planner aggregator:aggregator robot:robot-1 client:operator; do
    "$pki_tool" "${member%%:*}" "$pki" "${member#*:}" >>"$seek_logs/pki.log" 2>&1 ||
      seek_fail "seek-pki ${member%%:*} ${member#*:} failed (see $seek_logs/pki.log)"
  done
  printf '%s\n' "operator  planning statistics admin" "robot-*   planning statistics" >"$pki/access.list"
  local m="$pki/members"
  seek_planner_tls=(--tls-cert "$m/planner/cert.pem" --tls-key "$m/planner/key.pem"
    --tls-client-ca "$m/planner/identity_ca.pem" --access-list "$pki/access.list")
  seek_aggregator_tls=(--tls-cert "$m/aggregator/cert.pem" --tls-key "$m/aggregator/key.pem"
    --tls-client-ca "$m/aggregator/identity_ca.pem" --access-list "$pki/access.list"
    --fleet-credentials "$m/aggregator")
  seek_client_tls=(--tls-ca "$m/operator/identity_ca.pem" --tls-cert "$m/operator/cert.pem" --tls-key "$m/operator/key.pem")
  seek_agent_tls=(--robot-id robot-1 --fleet-credentials "$m/robot-1" --planner-tls-ca "$m/robot-1/identity_ca.pem"
    --planner-tls-cert "$m/robot-1/cert.pem" --planner-tls-key "$m/robot-1/key.pem")
}
