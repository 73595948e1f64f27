#pragma once
// seek executables running beside a test: output to a log file (or the test's own streams),
// killed (SIGKILL) when the object goes, or stopped politely (SIGTERM) or waited for.

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <optional>
#include <regex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/eventually.h"
#include "tests/support/process.h"

extern char** environ;

namespace seek::testing {

class BackgroundProcess {
 public:
  // `log` empty: the process writes to the test's stdout and stderr.
  BackgroundProcess(const std::vector<std::string>& args, const std::string& log) : log_(log) {
    std::string command = "exec";
    for (const std::string& a : args) command += " '" + a + "'";
    if (!log.empty()) command += " > '" + log + "' 2>&1";
    const char* argv[] = {"/bin/sh", "-c", command.c_str(), nullptr};
    posix_spawn(&pid_, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ);
  }
  ~BackgroundProcess() { kill_now(); }
  BackgroundProcess(const BackgroundProcess&) = delete;
  BackgroundProcess& operator=(const BackgroundProcess&) = delete;

  void kill_now() { signal_and_wait(SIGKILL); }
  // SIGTERM, then the exit code (128 + signal if a signal ended it).
  int terminate() { return signal_and_wait(SIGTERM); }
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = 0;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  pid_t pid() const { return pid_; }

  std::string log() const { return read_file(log_); }
  // The first group of `pattern` (or the whole match) if the log holds it now.
  std::optional<std::string> find_in_log(const std::string& pattern) const {
    const std::regex re(pattern);
    std::smatch match;
    const std::string text = log();
    if (!std::regex_search(text, match, re)) return std::nullopt;
    return match.size() > 1 ? match[1].str() : match[0].str();
  }
  // The first group of `pattern` once it appears in the log. Throws, with the log, when it has
  // not appeared within `timeout` (the test fails there, saying what it waited for).
  std::string await_log(const std::string& pattern,
                        std::chrono::milliseconds timeout = std::chrono::seconds(10)) const {
    std::optional<std::string> found;
    if (eventually([&] { return (found = find_in_log(pattern)).has_value(); }, timeout, pattern,
                   std::chrono::milliseconds(20))) {
      return *found;
    }
    throw std::runtime_error("timed out after " + std::to_string(timeout.count()) +
                             " ms waiting for /" + pattern + "/ in " + log_ + ":\n" + log());
  }

 private:
  int signal_and_wait(int signal) {
    if (pid_ <= 0) return -1;
    kill(pid_, signal);
    return wait();
  }
  std::string log_;
  pid_t pid_ = 0;
};

// A seek gRPC service (seek-planner, seek-aggregator) started with --listen 127.0.0.1:0: its
// address and metrics address as its log announces them.
class ServiceProcess : public BackgroundProcess {
 public:
  ServiceProcess(const std::vector<std::string>& args, const std::string& log)
      : BackgroundProcess(args, log) {
    address_ = await_log("listening on (127\\.0\\.0\\.1:[0-9]+)");
    metrics_ = find_in_log("metrics on http://(127\\.0\\.0\\.1:[0-9]+)/metrics").value_or("");
  }
  const std::string& address() const { return address_; }
  const std::string& metrics() const { return metrics_; }

 private:
  std::string address_, metrics_;
};

// seek-agent, on an FRI port of the system's choosing unless `args` name one (--fri-listen):
// fri_port() is the port it bound, as its log announces it. `args` exclude the program.
class AgentProcess : public BackgroundProcess {
 public:
  AgentProcess(std::vector<std::string> args, const std::string& log)
      : BackgroundProcess(with_program(std::move(args)), log) {
    fri_port_ = std::stoi(await_log("FRI remote on 127\\.0\\.0\\.1:([0-9]+)"));
  }
  int fri_port() const { return fri_port_; }

 private:
  static std::vector<std::string> with_program(std::vector<std::string> args) {
    bool has_port = false;
    for (const std::string& a : args) has_port = has_port || a == "--fri-listen";
    if (!has_port) args.insert(args.end(), {"--fri-listen", "127.0.0.1:0"});
    args.insert(args.begin(), binary("seek-agent"));
    return args;
  }
  int fri_port_ = 0;
};

// seek-sim's command line: a campaign of `trials` towards the FRI remote at 127.0.0.1:`port`,
// from starts uniform in a disc (centre, radius in m), its ground truth into `out`.
inline std::vector<std::string> sim_args(int port, int trials, double centre_x, double centre_y,
                                         double radius, const std::string& out) {
  return {binary("seek-sim"),
          "--remote",
          "127.0.0.1:" + std::to_string(port),
          "--trials",
          std::to_string(trials),
          "--start-centre",
          std::to_string(centre_x) + "," + std::to_string(centre_y),
          "--start-radius",
          std::to_string(radius),
          "-o",
          out};
}

}  // namespace seek::testing
