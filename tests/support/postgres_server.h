#pragma once
// A real PostgreSQL server for tests (Debian's postgresql 15): initdb into a fresh folder under
// the system's temporary directory, run as an unprivileged user (initdb and postgres refuse
// root: as root, the `postgres` user the package made, through setpriv), trust authentication
// for the role `seek`, listening on 127.0.0.1 on a free port. stop() is a fast shutdown;
// the destructor stops it and removes the folder.

#include <netinet/in.h>
#include <pwd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/support/background_process.h"
#include "tests/support/process.h"

namespace seek::testing {

// A TCP port on 127.0.0.1 that nothing listens on now.
inline int free_tcp_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address);
  getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  close(fd);
  return ntohs(address.sin_port);
}

// PostgreSQL's programs refuse root. As root, they run as the `postgres` user the package
// made (setpriv execs, so signals reach the program itself), with files given to that user;
// unprivileged, both are no-ops.
inline void give_to_postgres_user(const std::string& path) {
  if (geteuid() != 0) return;
  const passwd* user = getpwnam("postgres");
  if (user == nullptr || chown(path.c_str(), user->pw_uid, user->pw_gid) != 0)
    throw std::runtime_error("cannot give " + path + " to the postgres user");
}
inline std::vector<std::string> as_postgres_user(std::vector<std::string> args) {
  if (geteuid() == 0)
    args.insert(args.begin(),
                {"/usr/bin/setpriv", "--reuid=postgres", "--regid=postgres", "--init-groups"});
  return args;
}

// CREATE DATABASE through `admin_uri` (the server's postgres database); throws with psql's
// error.
inline void create_postgres_database(const std::string& admin_uri, const std::string& database) {
  const ProcessResult made =
      run_process({"/usr/bin/psql", admin_uri, "-q", "-c", "CREATE DATABASE \"" + database + "\""});
  if (made.exit_code != 0)
    throw std::runtime_error("CREATE DATABASE " + database + ": " + made.err);
}

class PostgresServer {
 public:
  static constexpr const char* kBin = "/usr/lib/postgresql/15/bin";

  // Why a server cannot be started here (a test skips with it), or nullopt.
  static std::optional<std::string> unavailable() {
    if (!std::filesystem::exists(std::string(kBin) + "/postgres"))
      return std::string("PostgreSQL 15 is not installed (apt-get install postgresql)");
    if (geteuid() == 0 && getpwnam("postgres") == nullptr)
      return std::string("running as root and there is no `postgres` user to run the server as");
    return std::nullopt;
  }

  // `settings`: more server settings, "name=value" each (postgres -c).
  explicit PostgresServer(const std::string& name, std::vector<std::string> settings = {})
      : settings_(std::move(settings)) {
    if (const auto why = unavailable()) throw std::runtime_error(*why);
    char pattern[] = "/tmp/seek-pg-XXXXXX";
    if (mkdtemp(pattern) == nullptr) throw std::runtime_error("cannot make a folder under /tmp");
    folder_ = pattern;
    data_ = folder_ + "/data";
    log_ = folder_ + "/" + name + ".log";
    give_to_postgres_user(folder_);
    const ProcessResult init =
        run_process(command({std::string(kBin) + "/initdb", "-D", data_, "-U", "seek",
                             "--auth=trust", "-E", "UTF8", "--no-sync"}));
    if (init.exit_code != 0) throw std::runtime_error("initdb failed:\n" + init.out + init.err);
    port_ = free_tcp_port();
    start();
  }
  ~PostgresServer() {
    stop();
    std::filesystem::remove_all(folder_);
  }
  PostgresServer(const PostgresServer&) = delete;
  PostgresServer& operator=(const PostgresServer&) = delete;

  // Starts (again) on the same port and waits until it accepts connections.
  void start() {
    // fsync stays on: the stores' durability is what is under test.
    std::vector<std::string> args = {std::string(kBin) + "/postgres",
                                     "-D",
                                     data_,
                                     "-p",
                                     std::to_string(port_),
                                     "-k",
                                     folder_,
                                     "-c",
                                     "listen_addresses=127.0.0.1",
                                     "-c",
                                     "max_connections=200"};
    for (const std::string& s : settings_) args.insert(args.end(), {"-c", s});
    process_ = std::make_unique<BackgroundProcess>(command(args), log_);
    for (int i = 0; i < 200; ++i) {
      const ProcessResult ready = run_process({std::string(kBin) + "/pg_isready", "-h", "127.0.0.1",
                                               "-p", std::to_string(port_), "-q"});
      if (ready.exit_code == 0) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    throw std::runtime_error("PostgreSQL did not start in 10 s:\n" + read_file(log_));
  }
  // Fast shutdown (SIGINT): connections are cut, as when a server goes away.
  void stop() {
    if (!process_) return;
    kill(process_->pid(), SIGINT);
    process_->wait();
    process_.reset();
  }

  // Serves TLS from now on (restarting): the certificate and key are copied into the server's
  // folder, the key readable by the server's user alone, as PostgreSQL requires.
  void use_tls(const std::string& certificate, const std::string& key) {
    namespace fs = std::filesystem;
    const std::string cert_copy = folder_ + "/server.pem", key_copy = folder_ + "/server.key";
    fs::copy_file(certificate, cert_copy, fs::copy_options::overwrite_existing);
    fs::copy_file(key, key_copy, fs::copy_options::overwrite_existing);
    fs::permissions(key_copy, fs::perms::owner_read | fs::perms::owner_write);
    give_to_postgres_user(cert_copy);
    give_to_postgres_user(key_copy);
    settings_.insert(settings_.end(),
                     {"ssl=on", "ssl_cert_file=" + cert_copy, "ssl_key_file=" + key_copy});
    stop();
    start();
  }

  // A new, empty database and its URI.
  std::string create_database(const std::string& database) const {
    create_postgres_database(uri("postgres"), database);
    return uri(database);
  }
  std::string uri(const std::string& database) const {
    return "postgresql://seek@127.0.0.1:" + std::to_string(port_) + "/" + database;
  }
  int port() const { return port_; }
  std::string log() const { return read_file(log_); }

 private:
  std::vector<std::string> command(std::vector<std::string> args) const {
    return as_postgres_user(std::move(args));
  }

  std::string folder_, data_, log_;
  std::vector<std::string> settings_;
  int port_ = 0;
  std::unique_ptr<BackgroundProcess> process_;
};

}  // namespace seek::testing
