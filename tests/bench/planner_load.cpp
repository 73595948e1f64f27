// A load generator for seek-planner: keeps N PlanSearch calls in flight (gRPC async API) for a
// while, then reports throughput, latency percentiles, errors and the server's memory, next to
// the in-process planning rate of this machine. It measures; it asserts nothing.
//
//   build/bin/seek-planner --listen 127.0.0.1:50051 --metrics off &
//   build/bin/planner_load --server 127.0.0.1:50051 --skill skill.json --server-pid $!
//
// --server takes several replicas as seek-agent does (HOST:PORT,HOST:PORT): calls go to them in
// turn through the same client shell (services/rpc/replicas.h), and each replica's share is
// reported.

#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "seek/v1/planner.grpc.pb.h"
#include "services/planner/convert/json.h"
#include "services/planner/convert/plan_convert.h"
#include "services/planner/convert/skill_convert.h"
#include "services/planner/plan/planner.h"
#include "services/rpc/replicas.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Call {
  grpc::ClientContext context;
  seek::v1::SearchPlan reply;
  grpc::Status status;
  std::unique_ptr<grpc::ClientAsyncResponseReader<seek::v1::SearchPlan>> reader;
  Clock::time_point started;
  std::size_t replica = 0;
};

long resident_kib(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  return values[static_cast<size_t>(q * static_cast<double>(values.size() - 1))];
}

double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"planner_load: sustained PlanSearch load against a seek-planner"};
  std::string server = "127.0.0.1:50051", skill_path;
  int concurrency = 64, samples = 300, server_pid = 0;
  double seconds = 60, in_process_seconds = 5;
  app.add_option("--server", server, "seek-planner HOST:PORT, or replicas joined by commas")
      ->capture_default_str();
  app.add_option("--skill", skill_path, "Skill JSON to plan with")->required();
  app.add_option("--concurrency", concurrency, "Calls kept in flight")->capture_default_str();
  app.add_option("--samples", samples, "TSHIX samples per plan")->capture_default_str();
  app.add_option("--seconds", seconds, "How long to keep the load up")->capture_default_str();
  app.add_option("--server-pid", server_pid, "Sample this process's resident memory every 5 s");
  app.add_option("--in-process-seconds", in_process_seconds,
                 "How long to measure the in-process rate")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::ifstream in(skill_path);
  std::stringstream text;
  text << in.rdbuf();
  seek::v1::PlanRequest request;
  seek::convert::from_json(text.str(), skill_path, request.mutable_skill());
  request.mutable_options()->mutable_tshix()->set_samples(static_cast<std::uint32_t>(samples));
  const seek::learn::Skill skill = seek::convert::from_proto(request.skill(), "skill");

  // The in-process rate on one core, for the ratio.
  {
    const auto begin = Clock::now();
    long plans = 0;
    while (std::chrono::duration<double>(Clock::now() - begin).count() < in_process_seconds) {
      request.mutable_options()->set_seed(static_cast<std::uint64_t>(plans));
      const auto plan =
          seek::plan::make_plan(skill, seek::convert::from_proto(request.options(), "options"));
      seek::v1::SearchPlan message = seek::convert::to_proto(plan);
      ++plans;
    }
    const double rate =
        static_cast<double>(plans) / std::chrono::duration<double>(Clock::now() - begin).count();
    std::printf(
        "in-process: %.1f plans/s on one core (%d samples, with conversion to the message)\n", rate,
        samples);
    std::printf("in-process x 2 cores: %.1f plans/s\n", 2 * rate);
    std::fflush(stdout);
  }

  seek::rpc::Replicas replicas(server, {}, "--server");
  std::vector<std::unique_ptr<seek::v1::Planner::Stub>> stubs;
  for (std::size_t i = 0; i < replicas.size(); ++i)
    stubs.push_back(seek::v1::Planner::NewStub(replicas.channel(i)));
  std::vector<long> served(replicas.size(), 0);
  grpc::CompletionQueue queue;
  std::uint64_t seed = 1000000;
  auto issue = [&] {
    auto* call = new Call;
    request.mutable_options()->set_seed(seed++);
    call->context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
    call->started = Clock::now();
    call->replica = replicas.next();
    call->reader = stubs[call->replica]->AsyncPlanSearch(&call->context, request, &queue);
    call->reader->Finish(&call->reply, &call->status, call);
  };

  const auto begin = Clock::now();
  const double cpu_begin = cpu_seconds();
  for (int i = 0; i < concurrency; ++i) issue();
  std::vector<double> latencies;
  long errors = 0, completed = 0, last_report_count = 0;
  auto next_report = begin + std::chrono::seconds(5);
  long first_rss = -1, last_rss = -1, peak_rss = -1;
  int in_flight = concurrency;
  void* tag = nullptr;
  bool ok = false;
  while (in_flight > 0 && queue.Next(&tag, &ok)) {
    auto* call = static_cast<Call*>(tag);
    --in_flight;
    ++completed;
    if (!ok || !call->status.ok()) {
      ++errors;
      if (errors <= 5) std::fprintf(stderr, "error: %s\n", call->status.error_message().c_str());
    } else {
      ++served[call->replica];
    }
    latencies.push_back(
        std::chrono::duration<double, std::milli>(Clock::now() - call->started).count());
    delete call;
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - begin).count() < seconds) {
      issue();
      ++in_flight;
    }
    if (now >= next_report) {
      const long rss = server_pid ? resident_kib(server_pid) : -1;
      if (first_rss < 0) first_rss = rss;
      last_rss = rss;
      peak_rss = std::max(peak_rss, rss);
      std::printf("%5.0f s: %6.1f plans/s over the last 5 s, server RSS %ld KiB\n",
                  std::chrono::duration<double>(now - begin).count(),
                  static_cast<double>(completed - last_report_count) / 5.0, rss);
      std::fflush(stdout);
      last_report_count = completed;
      next_report += std::chrono::seconds(5);
    }
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - begin).count();
  std::printf("\n%ld calls in %.1f s at %d in flight: %.1f plans/s, %ld errors\n", completed,
              elapsed, concurrency, static_cast<double>(completed) / elapsed, errors);
  std::printf("latency ms: p50 %.1f  p99 %.1f  p99.9 %.1f  max %.1f\n", percentile(latencies, 0.5),
              percentile(latencies, 0.99), percentile(latencies, 0.999),
              percentile(latencies, 1.0));
  for (std::size_t i = 0; i < replicas.size(); ++i)
    std::printf("replica %s: %ld plans (%.1f plans/s)\n", replicas.address(i).c_str(), served[i],
                static_cast<double>(served[i]) / elapsed);
  std::printf("load generator CPU: %.1f s (%.0f %% of one core)\n", cpu_seconds() - cpu_begin,
              100 * (cpu_seconds() - cpu_begin) / elapsed);
  if (server_pid)
    std::printf("server RSS KiB: first sample %ld, last %ld, peak %ld\n", first_rss, last_rss,
                peak_rss);
  return errors == 0 ? 0 : 1;
}
