#!/usr/bin/env bash
# Installs everything seek needs to build and run, from Debian 12 packages.
# Idempotent: packages already present are left alone, and nothing runs apt-get when all are.
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config clang libclang-rt-14-dev clang-format git
  # RPC and serialisation
  libgrpc++-dev libgrpc-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  # maths and optimisation
  libeigen3-dev libnlopt-cxx-dev
  # telemetry
  cyclonedds-dev cyclonedds-tools
  # simulation (MuJoCo's CMake target names libqhull's headers)
  libmujoco-dev libqhull-dev
  # command lines, logs, storage, metrics, hashing
  libcli11-dev libspdlog-dev libsqlite3-dev libsqlitecpp-dev prometheus-cpp-dev libssl-dev
  # the shared trial store (PostgreSQL through libpqxx; the tests start a real server), the
  # dashboard's HTTP(S) server and client (cpp-httplib, on OpenSSL 3), and civetweb, which
  # prometheus-cpp's metrics endpoint serves with
  libpqxx-dev postgresql libcpp-httplib-dev libcivetweb-dev
  # the replicated trial store's failover test: Patroni, the orchestrator, over etcd
  patroni etcd-server
  # tests: TLS certificates made at test time, the metrics endpoint read over HTTP, the
  # dashboard in a real browser
  openssl curl chromium fonts-liberation
  # nearest-neighbour search (itinerary candidate lists)
  libnanoflann-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # deployment: namespaces as hosts, containers (runc: crun refuses hybrid cgroups), a local
  # base image from Debian packages, container DNS
  iproute2 podman runc mmdebstrap podman-compose golang-github-containernetworking-plugin-dnsname
)
# Offline checks of the Kubernetes manifests: any kubectl will do (another vendor's package
# would conflict with Debian's).
command -v kubectl >/dev/null || packages+=(kubernetes-client)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$package")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "seek: all ${#packages[@]} Debian packages are installed"
  exit 0
fi

echo "seek: installing ${#missing[@]} missing Debian packages: ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null; then
    as_root=(sudo)
  else
    echo "seek: installing packages needs root; run this script as root (or install sudo)" >&2
    exit 1
  fi
else
  as_root=()
fi
"${as_root[@]}" apt-get update -q
DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "seek: dependencies installed"
