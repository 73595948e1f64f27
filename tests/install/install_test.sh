#!/usr/bin/env bash
# Installs the build into a temporary prefix, then uses every installed program from there:
# each answers --help, and the planner's core works end to end (fit, plan) with no build tree.
set -euo pipefail
build=$1 source=$2
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT

cmake --install "$build" --prefix "$prefix" >/dev/null
for program in seek-planner seek-aggregator seek-agent seek-sim seekctl; do
  [[ -x $prefix/bin/$program ]] || { echo "FAIL: $program is not installed in $prefix/bin" >&2; exit 1; }
  "$prefix/bin/$program" --help >/dev/null || { echo "FAIL: $program --help" >&2; exit 1; }
done
# Test and benchmark programs stay in the build tree.
if ls "$prefix/bin" | grep -qE '_tests$|_bench$|_fuzzer$'; then
  echo "FAIL: test or benchmark programs were installed: $(ls "$prefix/bin")" >&2
  exit 1
fi
[[ -f $prefix/share/seek/cyclonedds/loopback.xml ]] || { echo "FAIL: the Cyclone configurations are not installed" >&2; exit 1; }

work=$(mktemp -d -p "$prefix")
cd "$work"
"$prefix/bin/seekctl" fit "$source"/clients/data/demos/peg2d/*.csv --motion x,y --wrench fx,fy -o skill.json >/dev/null
"$prefix/bin/seekctl" plan skill.json --samples 100 --seed 3 -o plan.csv >/dev/null
[[ $(wc -l < plan.csv) -gt 10 ]] || { echo "FAIL: the installed seekctl planned nothing" >&2; exit 1; }
echo "installed into $prefix: $(ls "$prefix/bin" | tr '\n' ' ')"
