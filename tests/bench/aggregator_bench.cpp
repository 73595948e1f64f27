// seek-aggregator's statistics over a store of 10^5 trials: the SQLite read alone, the read
// plus grouping (what GetStats does), and GetStats over gRPC on loopback. It measures only.

#include <benchmark/benchmark.h>
#include <grpcpp/create_channel.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <memory>

#include "services/aggregator/aggregator_server.h"
#include "services/aggregator/sqlite_trial_store.h"
#include "services/aggregator/statistics.h"

namespace {

constexpr int kTrials = 100000;

std::string store_path() {
  static const std::string path = [] {
    const std::string p = std::filesystem::temp_directory_path() /
                          ("seek_aggregator_bench_" + std::to_string(getpid()) + ".db");
    seek::aggregate::SqliteTrialStore store(p);
    std::vector<seek::v1::TrialRecord> batch;
    const char* planners[] = {"tshix", "ergodic", "spiral", "random_walk"};
    for (int i = 0; i < kTrials; ++i) {
      seek::v1::TrialRecord r;
      r.set_robot_id("robot-" + std::to_string(i % 32));
      r.set_trial_id(r.robot_id() + "/1/" + std::to_string(i));
      r.set_campaign(1 + i % 10);
      r.set_trial(static_cast<std::uint32_t>(i));
      r.set_skill_id(i % 3 ? "sha256:peg" : "sha256:socket");
      r.set_planner(planners[i % 4]);
      if (i % 4 == 0) r.mutable_options()->mutable_tshix()->set_samples(i % 8 == 0 ? 300 : 100);
      r.set_success(i % 5 != 0);
      r.set_outcome(r.success() ? "success" : "plan exhausted");
      r.set_time_to_success(r.success() ? 1.0 + (i * 7919 % 600) / 10.0 : 0);
      r.set_duration(70);
      r.set_max_force(30 + i % 20);
      r.set_finished_at(1.7e9 + i);
      r.set_label(i % 2 ? "table1" : "table2");
      batch.push_back(std::move(r));
      if (batch.size() == 5000) {
        store.insert(batch, 1.7e9);
        batch.clear();
      }
    }
    return p;
  }();
  return path;
}

seek::v1::StatsRequest by_planner_and_samples() {
  seek::v1::StatsRequest request;
  request.add_group_by("planner");
  request.add_group_by("samples");
  return request;
}

void BM_SelectAll(benchmark::State& state) {
  seek::aggregate::SqliteTrialStore store(store_path());
  for (auto _ : state) benchmark::DoNotOptimize(store.select({}));
  state.SetItemsProcessed(state.iterations() * kTrials);
}
BENCHMARK(BM_SelectAll)->Unit(benchmark::kMillisecond);

void BM_StatsInProcess(benchmark::State& state) {
  seek::aggregate::SqliteTrialStore store(store_path());
  const auto request = by_planner_and_samples();
  for (auto _ : state)
    benchmark::DoNotOptimize(seek::aggregate::summarise(store.select(request.filter()), request));
  state.SetItemsProcessed(state.iterations() * kTrials);
}
BENCHMARK(BM_StatsInProcess)->Unit(benchmark::kMillisecond);

void BM_StatsOneRobotInProcess(benchmark::State& state) {
  seek::aggregate::SqliteTrialStore store(store_path());
  auto request = by_planner_and_samples();
  request.mutable_filter()->set_robot_id("robot-7");
  for (auto _ : state)
    benchmark::DoNotOptimize(seek::aggregate::summarise(store.select(request.filter()), request));
}
BENCHMARK(BM_StatsOneRobotInProcess)->Unit(benchmark::kMillisecond);

void BM_GetStatsOverGrpc(benchmark::State& state) {
  spdlog::set_level(spdlog::level::warn);  // no log line per call
  seek::aggregate::AggregatorOptions options;
  options.listen = "127.0.0.1:0";
  options.database = store_path();
  options.listener.fleet.fleet = "bench-" + std::to_string(getpid());
  seek::aggregate::AggregatorServer server(options);
  auto stub = seek::v1::Aggregator::NewStub(
      grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()));
  const auto request = by_planner_and_samples();
  for (auto _ : state) {
    grpc::ClientContext context;
    seek::v1::StatsReply reply;
    if (!stub->GetStats(&context, request, &reply).ok()) state.SkipWithError("GetStats failed");
  }
}
BENCHMARK(BM_GetStatsOverGrpc)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
