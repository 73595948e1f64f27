// Fitting a 6-D Gaussian mixture to 10^5 samples with K = 1..5 and BIC selection, against
// scikit-learn on the same data (reference/sklearn_gmm.py; its figures are read from
// reference/sklearn_gmm_6d*.txt and printed beside ours).

#include <benchmark/benchmark.h>

#include <fstream>
#include <map>
#include <sstream>

#include "services/planner/learn/mixture_fit.h"
#include "tests/bench/bench_data.h"

namespace seek::bench {
namespace {

const Eigen::MatrixXd& data() {
  static const Eigen::MatrixXd d = gmm_benchmark_data(100000);
  return d;
}

// "total seconds 1.75" and "K 4 seconds 0.27 mean_log_likelihood 23.76 ..." lines.
std::map<std::string, double> read_reference(const std::string& name) {
  std::map<std::string, double> out;
  std::ifstream in(std::string(SEEK_SOURCE_DIR) + "/tests/bench/reference/" + name);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string first;
    words >> first;
    if (first == "total") {
      std::string key;
      double value;
      words >> key >> value;
      out["total_seconds"] = value;
    } else if (first == "bic_choice") {
      std::string k_word, ll_word;
      double k, ll;
      words >> k_word >> k >> ll_word >> ll;
      out["bic_k"] = k;
      out["bic_mean_log_likelihood"] = ll;
    }
  }
  return out;
}

learn::MixtureFitOptions options_for(bool sklearn_settings) {
  learn::MixtureFitOptions options;
  if (sklearn_settings) {
    options.restarts = 1;
    options.absolute_regularisation = Eigen::VectorXd::Constant(6, 1e-6);
  }
  return options;
}

void report(benchmark::State& state, const learn::MixtureSelection& selection) {
  state.counters["K"] = static_cast<double>(selection.best.mixture.components.size());
  state.counters["mean_loglik"] = selection.best.mean_log_likelihood;
  for (const char* file : {"sklearn_gmm_6d.txt", "sklearn_gmm_6d_single_thread.txt"}) {
    const auto reference = read_reference(file);
    if (!reference.count("total_seconds")) continue;
    const std::string suffix =
        std::string(file).find("single") != std::string::npos ? "_1thread" : "";
    state.counters["sklearn_s" + suffix] = reference.at("total_seconds");
    state.counters["sklearn_loglik" + suffix] = reference.at("bic_mean_log_likelihood");
    // Speed-up: sklearn seconds per fit over ours (items/s of 1 fit => seconds^-1).
    state.counters["speedup_vs_sklearn" + suffix] = benchmark::Counter(
        reference.at("total_seconds"), benchmark::Counter::kIsIterationInvariantRate);
  }
}

// seek's defaults: relative covariance floor, 3 k-means++ restarts.
void BM_FitGmm6dSelectByBic(benchmark::State& state) {
  const bool sklearn_settings = state.range(0) == 1;
  learn::MixtureSelection selection;
  for (auto _ : state) {
    selection = learn::select_gaussian_mixture(data(), 5, options_for(sklearn_settings));
    benchmark::DoNotOptimize(selection);
  }
  report(state, selection);
  state.SetLabel(sklearn_settings ? "sklearn settings: 1 init, reg_covar 1e-6"
                                  : "seek defaults: 3 inits, relative floor");
}
BENCHMARK(BM_FitGmm6dSelectByBic)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(3);

void BM_FitGmm6dFixedK(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  learn::MixtureFit fit;
  for (auto _ : state) {
    fit = learn::fit_gaussian_mixture(data(), k, options_for(false));
    benchmark::DoNotOptimize(fit);
  }
  state.counters["iterations"] = fit.iterations;
  state.counters["mean_loglik"] = fit.mean_log_likelihood;
}
BENCHMARK(BM_FitGmm6dFixedK)->DenseRange(1, 5)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace seek::bench

BENCHMARK_MAIN();
