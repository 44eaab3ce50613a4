// The CMA-ES benchmark. Each run starts as the convergence tests in tests/control/cmaes_test.cpp
// do: sphere and ellipsoid from m0 = (3, ..., 3), Rosenbrock from m0 = 0, σ0 = 1, C0 = I; run
// `seed` draws candidate i of generation g from Rng(seed, g, i). A run succeeds at the first
// evaluation with f < 1e-10 (counted one by one, in candidate order). It fails when it used
// --max-evals, or when it is stuck in a local minimum (Rosenbrock has one near x1 = −1): a
// generation whose fitness values all agree to 1e-12 relative (the ranking is then rounding
// noise and σ no longer shrinks), or σ·max(D) < 1e-14 (nothing is left to search).

#include "bench_cmaes.h"

#include <Eigen/Core>
#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "../../src/app/cli.h"
#include "kumite/control/cmaes.h"
#include "kumite/control/test_functions.h"

namespace po = boost::program_options;

namespace kumite::bench {
namespace {

constexpr double kTarget = 1e-10;

using test_functions::ellipsoid;
using test_functions::rosenbrock;
using test_functions::sphere;

struct Problem {
  std::function<double(const Eigen::VectorXd&)> f;
  double start = 0;  // every coordinate of m0
};

Problem problemNamed(const std::string& name) {
  if (name == "sphere") return {sphere, 3.0};
  if (name == "ellipsoid") return {ellipsoid, 3.0};
  if (name == "rosenbrock") return {rosenbrock, 0.0};
  throw po::error("--function must be sphere, ellipsoid or rosenbrock, not '" + name + "'");
}

struct Run {
  std::uint64_t seed = 0;
  long evaluations = 0;
  bool reached = false;
  double best = 0;
};

Run runOnce(const Problem& p, int dim, int lambda, std::uint64_t seed, long max_evals) {
  CmaesParams params;
  params.lambda = lambda;
  Cmaes es(Eigen::VectorXd::Constant(dim, p.start), 1.0, params);
  Run r{seed, 0, false, std::numeric_limits<double>::infinity()};
  while (r.evaluations < max_evals && es.sigma() * es.axisLengths().maxCoeff() >= 1e-14) {
    const auto x = es.ask(es.populationSize(), [&](int i) { return Rng(seed, es.generation(), i); });
    std::vector<double> f(x.size());
    for (std::size_t i = 0; i < x.size() && r.evaluations < max_evals; ++i) {
      f[i] = p.f(x[i]);
      ++r.evaluations;
      r.best = std::min(r.best, f[i]);
      if (f[i] < kTarget) {
        r.reached = true;
        return r;
      }
    }
    if (r.evaluations >= max_evals) break;
    const auto [lo, hi] = std::minmax_element(f.begin(), f.end());
    if (*hi - *lo <= 1e-12 * std::abs(*lo)) break;
    es.tell(x, f);
  }
  return r;
}

double median(std::vector<long> v) {
  std::sort(v.begin(), v.end());
  const std::size_t k = v.size() / 2;
  return v.size() % 2 ? static_cast<double>(v[k]) : 0.5 * static_cast<double>(v[k - 1] + v[k]);
}

nlohmann::ordered_json json(const std::string& function, int dim, int lambda, long max_evals, const std::vector<Run>& runs) {
  std::vector<long> ok;
  for (const Run& r : runs)
    if (r.reached) ok.push_back(r.evaluations);
  nlohmann::ordered_json j = {{"function", function}, {"dim", dim},
                              {"lambda", lambda},     {"seeds", runs.size()},
                              {"target", kTarget},    {"max_evals", max_evals},
                              {"reached", ok.size()}, {"failed", runs.size() - ok.size()}};
  if (!ok.empty()) {
    j["median_evaluations"] = median(ok);
    j["min_evaluations"] = *std::min_element(ok.begin(), ok.end());
    j["max_evaluations"] = *std::max_element(ok.begin(), ok.end());
  }
  j["runs"] = nlohmann::ordered_json::array();
  for (const Run& r : runs)  // JSON has no inf: a best that is not finite is null
    j["runs"].push_back({{"seed", r.seed},
                         {"evaluations", r.evaluations},
                         {"reached", r.reached},
                         {"best", std::isfinite(r.best) ? nlohmann::ordered_json(r.best) : nlohmann::ordered_json()}});
  return j;
}

}  // namespace

int runCmaesBench(const std::vector<std::string>& args) {
  po::options_description options("kumite-bench cmaes: evaluations CMA-ES needs to reach f < 1e-10 (seeds 0..K-1)");
  options.add_options()("help,h", "show this help")("function", po::value<std::string>()->required()->value_name("NAME"),
                                                    "sphere, ellipsoid (condition 1e6) or rosenbrock")(
      "dim", po::value<int>()->required()->value_name("N"), "dimension, 1..1000")(
      "seeds", po::value<int>()->required()->value_name("K"), "number of runs, seeds 0..K-1")(
      "lambda", po::value<int>()->default_value(0)->value_name("L"), "population size; 0: 4 + floor(3 ln N)")(
      "max-evals", po::value<long>()->default_value(0)->value_name("E"), "evaluation budget per run; 0: 10000 N")(
      "json", po::value<std::string>()->value_name("FILE"), "also write the summary and every run as JSON");

  std::string function, json_path;
  int dim = 0, seeds = 0, lambda = 0;
  long max_evals = 0;
  Problem problem;
  try {
    po::variables_map vm;
    const po::positional_options_description none;  // refuses stray words
    po::store(po::command_line_parser(args).options(options).positional(none).run(), vm);
    if (vm.count("help")) {
      std::cout << options
                << "\nPrints the median and range of evaluations over the runs that reached 1e-10, and how\n"
                   "many did not. Sphere and ellipsoid start at (3, ..., 3), Rosenbrock at 0; sigma0 = 1.\n";
      return 0;
    }
    po::notify(vm);
    function = vm["function"].as<std::string>();
    problem = problemNamed(function);
    dim = vm["dim"].as<int>();
    seeds = vm["seeds"].as<int>();
    lambda = vm["lambda"].as<int>();
    max_evals = vm["max-evals"].as<long>();
    if (vm.count("json")) json_path = vm["json"].as<std::string>();
    if (dim < 1 || dim > 1000) throw po::error("--dim must be in 1..1000, got " + std::to_string(dim));
    if (seeds < 1) throw po::error("--seeds must be at least 1, got " + std::to_string(seeds));
    if (lambda != 0 && lambda < 2) throw po::error("--lambda must be 0 (default) or at least 2, got " + std::to_string(lambda));
    if (max_evals < 0) throw po::error("--max-evals must not be negative, got " + std::to_string(max_evals));
  } catch (const po::error& e) {
    std::fprintf(stderr, "kumite-bench cmaes: %s\nTry 'kumite-bench cmaes --help'.\n", e.what());
    return 2;
  }
  if (lambda == 0) lambda = defaultPopulationSize(dim);
  if (max_evals == 0) max_evals = 10000L * dim;

  std::vector<Run> runs;
  for (int s = 0; s < seeds; ++s) {
    runs.push_back(runOnce(problem, dim, lambda, static_cast<std::uint64_t>(s), max_evals));
    const Run& r = runs.back();
    std::fprintf(stderr, "cmaes: run %d/%d seed %d: %s after %ld evaluations (best %.3g)\n", s + 1, seeds, s,
                 r.reached ? "reached" : "FAILED", r.evaluations, r.best);
  }

  std::vector<long> ok;
  for (const Run& r : runs)
    if (r.reached) ok.push_back(r.evaluations);
  std::printf("function=%s dim=%d lambda=%d seeds=%d target=1e-10 max_evals=%ld\n", function.c_str(), dim, lambda, seeds,
              max_evals);
  if (ok.empty())
    std::printf("evaluations: none of the runs reached the target; failed=%d/%d\n", seeds, seeds);
  else
    std::printf("evaluations: median=%.1f range=%ld-%ld failed=%zu/%d\n", median(ok), *std::min_element(ok.begin(), ok.end()),
                *std::max_element(ok.begin(), ok.end()), runs.size() - ok.size(), seeds);

  if (!json_path.empty()) {
    try {
      app::writeJson(json_path, json(function, dim, lambda, max_evals, runs));
    } catch (const std::runtime_error& e) {
      std::fprintf(stderr, "kumite-bench cmaes: %s\n", e.what());
      return 1;
    }
  }
  return 0;
}

}  // namespace kumite::bench
