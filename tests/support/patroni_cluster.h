#pragma once
// A replicated PostgreSQL for tests, run by the orchestrator plants run for it: Patroni 3.0.2
// (Debian's) over a one-member etcd 3.4, with Debian's PostgreSQL 15 on every node. Patroni
// bootstraps the first node, clones the others from it (pg_basebackup) and, in synchronous
// mode, names a standby in the primary's synchronous_standby_names, so a commit returns only
// once it is on two servers. When the primary's leader key expires (ttl 10 s), the
// synchronous standby takes it and is promoted.
//
// Every node is 127.0.0.1 on free ports, in a fresh folder under /tmp, run as the `postgres`
// user when the test is root; trust authentication for the role `seek`. kill_node() is the
// machine going: its Patroni and its PostgreSQL, SIGKILL at once. The destructor stops it all
// and removes the folder.

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/background_process.h"
#include "tests/support/eventually.h"
#include "tests/support/postgres_server.h"
#include "tests/support/process.h"

namespace seek::testing {

class PatroniCluster {
 public:
  // How often waits ask (each ask is a curl or a psql).
  static constexpr std::chrono::milliseconds kPoll{200};

  // Why a cluster cannot be started here (a test skips with it), or nullopt.
  static std::optional<std::string> unavailable() {
    if (auto why = PostgresServer::unavailable()) return why;
    for (const char* program : {"/usr/bin/patroni", "/usr/bin/etcd", "/usr/bin/curl"}) {
      if (!std::filesystem::exists(program))
        return std::string(program) +
               " is not installed (apt-get install patroni etcd-server curl)";
    }
    return std::nullopt;
  }

  PatroniCluster(const std::string& scope, int nodes) : scope_(scope) {
    if (const auto why = unavailable()) throw std::runtime_error(*why);
    char pattern[] = "/tmp/seek-patroni-XXXXXX";
    if (mkdtemp(pattern) == nullptr) throw std::runtime_error("cannot make a folder under /tmp");
    folder_ = pattern;
    // A cluster that fails to come up takes down what it started: its postmasters are not this
    // process's children, and would outlive a half-built cluster.
    try {
      start(scope, nodes);
    } catch (...) {
      shut_down();
      throw;
    }
  }
  ~PatroniCluster() { shut_down(); }
  PatroniCluster(const PatroniCluster&) = delete;
  PatroniCluster& operator=(const PatroniCluster&) = delete;

  int size() const { return static_cast<int>(nodes_.size()); }
  const std::string& name(int node) const { return nodes_.at(node).name; }

  // The node whose Patroni says it is the primary (its REST /primary answers 200), or -1.
  int leader() const {
    for (std::size_t i = 0; i < nodes_.size(); ++i)
      if (nodes_[i].patroni && rest_status(i, "/primary") == 200) return static_cast<int>(i);
    return -1;
  }
  // True once one node leads and every other live node is its streaming synchronous standby.
  bool replicating() const {
    const int primary = leader();
    if (primary < 0) return false;
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      if (static_cast<int>(i) == primary || !nodes_[i].patroni) continue;
      if (rest_status(i, "/sync") != 200) return false;
    }
    return true;
  }

  // The node goes, as a machine does: Patroni and its PostgreSQL (which Patroni started in a
  // session of its own) are killed at once, with no shutdown.
  void kill_node(int node) { stop_node(static_cast<std::size_t>(node), SIGKILL); }

  // Every node, for libpq to find the read-write one: what an aggregator is given.
  std::string uri(const std::string& database) const {
    std::string hosts;
    for (const Node& n : nodes_)
      hosts +=
          (hosts.empty() ? "" : ",") + std::string("127.0.0.1:") + std::to_string(n.postgres_port);
    return "postgresql://seek@" + hosts + "/" + database + "?target_session_attrs=read-write";
  }
  // One node alone.
  std::string node_uri(int node, const std::string& database) const {
    return "postgresql://seek@127.0.0.1:" + std::to_string(nodes_.at(node).postgres_port) + "/" +
           database;
  }
  // Creates a database on the primary (replicated to the standbys) and returns uri(database).
  std::string create_database(const std::string& database) const {
    create_postgres_database(uri("postgres"), database);
    return uri(database);
  }
  // psql -At on one node: the rows, '|' between columns.
  std::string query(int node, const std::string& database, const std::string& sql) const {
    const ProcessResult result =
        run_process({"/usr/bin/psql", node_uri(node, database), "-At", "-c", sql});
    if (result.exit_code != 0) throw std::runtime_error(sql + ": " + result.err);
    return result.out;
  }

  // Patroni's log (which holds PostgreSQL's start and promotion) of one node.
  std::string log(int node) const { return read_file(nodes_.at(node).folder + "/patroni.log"); }

 private:
  struct Node {
    std::string name, folder;
    int postgres_port = 0, rest_port = 0;
    std::unique_ptr<BackgroundProcess> patroni;
  };

  void start_etcd() {
    const std::string client = "http://127.0.0.1:" + std::to_string(etcd_port_ = free_tcp_port());
    const std::string peer = "http://127.0.0.1:" + std::to_string(free_tcp_port());
    etcd_ = std::make_unique<BackgroundProcess>(
        std::vector<std::string>{"/usr/bin/etcd", "--name", "etcd", "--data-dir", folder_ + "/etcd",
                                 "--listen-client-urls", client, "--advertise-client-urls", client,
                                 "--listen-peer-urls", peer, "--initial-advertise-peer-urls", peer,
                                 "--initial-cluster", "etcd=" + peer},
        folder_ + "/etcd.log");
    const bool ready = eventually(
        [&] {
          return run_process({"/usr/bin/curl", "-sf", client + "/health"}).out.find("true") !=
                 std::string::npos;
        },
        std::chrono::seconds(20), "etcd answers /health", kPoll);
    if (!ready)
      throw std::runtime_error("etcd did not start:\n" + read_file(folder_ + "/etcd.log"));
  }

  // Patroni's configuration: loop_wait + 2 retry_timeout <= ttl, as Patroni requires.
  std::string configuration(const Node& n) const {
    const std::string rest = "127.0.0.1:" + std::to_string(n.rest_port);
    const std::string postgres = "127.0.0.1:" + std::to_string(n.postgres_port);
    return "scope: " + scope_ + "\nname: " + n.name + "\nlog:\n  dir: " + n.folder +
           "\nrestapi:\n  listen: " + rest + "\n  connect_address: " + rest +
           "\netcd3:\n  hosts: 127.0.0.1:" + std::to_string(etcd_port_) +
           "\nbootstrap:\n"
           "  dcs:\n"
           "    ttl: 10\n"
           "    loop_wait: 1\n"
           "    retry_timeout: 4\n"
           "    synchronous_mode: true\n"
           "    postgresql:\n"
           "      use_pg_rewind: false\n"
           "      parameters:\n"
           "        max_connections: 200\n"
           "  initdb:\n"
           "    - encoding: UTF8\n"
           "    - auth: trust\n"
           "  pg_hba:\n"
           "    - host replication replicator 127.0.0.1/32 trust\n"
           "    - host all all 127.0.0.1/32 trust\n"
           "postgresql:\n  listen: " +
           postgres + "\n  connect_address: " + postgres + "\n  data_dir: " + n.folder +
           "/data\n  bin_dir: " + PostgresServer::kBin + "\n  pgpass: " + n.folder +
           "/pgpass\n"
           "  authentication:\n"
           "    superuser:\n"
           "      username: seek\n"
           "    replication:\n"
           "      username: replicator\n"
           "  parameters:\n"
           "    unix_socket_directories: " +
           n.folder +
           "\n"
           "watchdog:\n"
           "  mode: off\n";
  }

  // etcd, then the nodes: the first bootstraps, the others clone it.
  void start(const std::string& scope, int nodes) {
    give_to_postgres_user(folder_);
    start_etcd();
    for (int i = 0; i < nodes; ++i) {
      Node node;
      node.name = scope + "-" + std::to_string(i);
      node.folder = folder_ + "/" + node.name;
      node.postgres_port = free_tcp_port();
      node.rest_port = free_tcp_port();
      std::filesystem::create_directories(node.folder);
      give_to_postgres_user(node.folder);
      nodes_.push_back(std::move(node));
    }
    // The first node bootstraps the cluster alone; the others then clone it.
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      start_node(i);
      if (i == 0 && !eventually([&] { return leader() == 0; }, std::chrono::seconds(60),
                                "the first node leads", kPoll)) {
        throw std::runtime_error("Patroni did not bootstrap in 60 s:\n" + log(0));
      }
    }
  }

  void shut_down() {
    for (std::size_t i = 0; i < nodes_.size(); ++i) stop_node(i, SIGINT);
    etcd_.reset();
    std::filesystem::remove_all(folder_);
  }

  void start_node(std::size_t i) {
    Node& n = nodes_[i];
    const std::string config = n.folder + "/patroni.yml";
    std::ofstream(config) << configuration(n);
    n.patroni = std::make_unique<BackgroundProcess>(as_postgres_user({"/usr/bin/patroni", config}),
                                                    n.folder + "/patroni.out");
  }

  // Patroni first (so that it cannot restart PostgreSQL), then the postmaster: `signal`
  // SIGINT is a fast shutdown, SIGKILL the machine going.
  void stop_node(std::size_t i, int signal) {
    Node& n = nodes_[i];
    if (!n.patroni) return;
    n.patroni->kill_now();
    n.patroni.reset();
    std::ifstream pid_file(n.folder + "/data/postmaster.pid");
    pid_t postmaster = 0;
    if (!(pid_file >> postmaster) || postmaster <= 0) return;
    kill(postmaster, signal);
    // The postmaster is not this process's child: wait for it to be gone.
    eventually([&] { return gone(postmaster); }, std::chrono::seconds(10), "the postmaster exits",
               kPoll);
  }

  // Not running: no such process, or a zombie that init has yet to reap.
  static bool gone(pid_t pid) {
    if (kill(pid, 0) != 0) return true;
    const std::string stat = read_file("/proc/" + std::to_string(pid) + "/stat");
    const auto state = stat.rfind(')');
    return state != std::string::npos && stat.size() > state + 2 && stat[state + 2] == 'Z';
  }

  int rest_status(std::size_t i, const std::string& path) const {
    const ProcessResult r =
        run_process({"/usr/bin/curl", "-s", "-o", "/dev/null", "-w", "%{http_code}", "--max-time",
                     "2", "http://127.0.0.1:" + std::to_string(nodes_[i].rest_port) + path});
    try {
      return std::stoi(r.out);
    } catch (const std::exception&) {
      return 0;
    }
  }

  std::string scope_, folder_;
  int etcd_port_ = 0;
  std::unique_ptr<BackgroundProcess> etcd_;
  std::vector<Node> nodes_;
};

}  // namespace seek::testing
