#include "bench_physics.h"

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../../src/app/cli.h"
#include "bench_common.h"
#include "kumite/sim/scenario.h"

namespace po = boost::program_options;

namespace kumite::bench {
namespace {

bool armsTouch(const World& w) {
  for (const auto& c : w.contacts())
    if (c.fighter_a != c.fighter_b) return true;
  return false;
}

}  // namespace

int runPhysicsBench(const std::vector<std::string>& args) {
  po::options_description opts("kumite-bench physics: cost of the two-fighter world");
  opts.add_options()("help,h", "show this help")("frames", po::value<int>()->default_value(600)->value_name("N"),
                                                 "frames of the random scenario to time")(
      "repeat", po::value<int>()->default_value(5)->value_name("R"), "times to repeat the timing (best is reported)")(
      "json", po::value<std::string>()->value_name("FILE"), "also write the numbers as JSON");
  app::addDataOption(opts);
  const auto vm = app::parseArgs(args, opts);
  if (vm.count("help")) {
    std::cout << opts;
    return 0;
  }
  const int frames = vm["frames"].as<int>(), repeat = vm["repeat"].as<int>();
  if (frames < 10 || repeat < 1) throw app::UsageError("--frames must be >= 10 and --repeat >= 1");
  const Model model = app::loadModelFrom(vm);
  const auto states = scenarioStates(model, frames, 3, 0.8);
  std::vector<std::pair<Action, Action>> actions;
  int contact_frames = 0;
  {
    World w(model);
    for (const auto& s : states) {
      actions.emplace_back(scenarioAction(model, Scenario::Random, 3, 0, s.frame),
                           scenarioAction(model, Scenario::Random, 3, 1, s.frame));
      w.load(s);
      w.step(actions.back().first, actions.back().second);
      contact_frames += armsTouch(w);
    }
  }
  World w(model);
  // Best (least disturbed) time of a load alone and of a load plus a step, each over the
  // repeats; the step's cost is their difference. Taking the minimum of each separately
  // keeps one stall in a load pass from making the difference negative.
  double best_load = 1e9, best_load_step = 1e9;
  app::Progress progress("repeats", static_cast<std::uint64_t>(repeat), app::stderrIsTerminal());
  for (int r = 0; r < repeat; ++r) {
    // Frame cost: load each recorded state and step it (the planner's pattern).
    double t0 = nowSeconds();
    for (std::size_t i = 0; i < states.size(); ++i) w.load(states[i]);
    const double load_s = nowSeconds() - t0;
    t0 = nowSeconds();
    for (std::size_t i = 0; i < states.size(); ++i) {
      w.load(states[i]);
      w.step(actions[i].first, actions[i].second);
    }
    const double load_step_s = nowSeconds() - t0;
    best_load = std::min(best_load, load_s / static_cast<double>(states.size()));
    best_load_step = std::min(best_load_step, load_step_s / static_cast<double>(states.size()));
    progress.update(static_cast<std::uint64_t>(r + 1));
  }
  progress.finish();
  const double best_step = std::max(0.0, best_load_step - best_load);
  const double us_frame = best_step * 1e6, us_sub = us_frame / model.physics.substeps, us_load = best_load * 1e6;
  std::printf("physics: two fighters, random scenario at 0.8 m, %zu frames (%d with fighter-fighter contact), best of %d\n",
              states.size(), contact_frames, repeat);
  std::printf("  settings: Bullet 3.24 float64, btMultiBody + btSimpleBroadphase, %d substeps of %.3f ms, %d solver iterations\n",
              model.physics.substeps, 1000.0 * model.paper.dt / model.physics.substeps, model.physics.solver_iterations);
  std::printf("  us per 1/30 s frame: %8.1f\n  us per substep:      %8.1f\n  us per state load:   %8.1f\n", us_frame, us_sub,
              us_load);
  std::printf("  real-time factor of one world: %.0fx\n", (1e6 / 30.0) / us_frame);
  if (vm.count("json"))
    app::writeJson(vm["json"].as<std::string>(), nlohmann::ordered_json{{"us_per_frame", us_frame},
                                                                        {"us_per_substep", us_sub},
                                                                        {"us_per_load", us_load},
                                                                        {"substeps", model.physics.substeps},
                                                                        {"solver_iterations", model.physics.solver_iterations},
                                                                        {"frames", states.size()},
                                                                        {"contact_frames", contact_frames}});
  return 0;
}

int runSubstepsBench(const std::vector<std::string>& args) {
  po::options_description opts("kumite-bench substeps: which substep count keeps punches and contacts stable");
  opts.add_options()("help,h", "show this help")("counts", po::value<std::string>()->default_value("2,3,4,6,8,12"),
                                                 "substep counts to compare, comma-separated")(
      "reference", po::value<int>()->default_value(24), "substep count of the reference")(
      "frames", po::value<int>()->default_value(600), "frames of the random scenario")(
      "window", po::value<int>()->default_value(10), "frames compared after each start state")(
      "json", po::value<std::string>()->value_name("FILE"), "also write the table as JSON");
  app::addDataOption(opts);
  const auto vm = app::parseArgs(args, opts);
  if (vm.count("help")) {
    std::cout << opts
              << "\nFor each count: from every 10th state of a reference run, both run `window` frames with the\n"
                 "same actions; the hand-position error is the largest distance between the two runs' hands.\n"
                 "Saturated frames: a joint reached Bullet's speed clamp (an exploding actuator).\n";
    return 0;
  }
  std::vector<int> counts;
  {
    std::stringstream ss(vm["counts"].as<std::string>());
    for (std::string t; std::getline(ss, t, ',');) {
      try {
        counts.push_back(std::stoi(t));
      } catch (const std::exception&) {
        throw app::UsageError("--counts must be comma-separated integers, got '" + t + "'");
      }
      if (counts.back() < 1 || counts.back() > 64) throw app::UsageError("substep counts must be in [1, 64]");
    }
  }
  const int frames = vm["frames"].as<int>(), window = vm["window"].as<int>(), ref_n = vm["reference"].as<int>();
  if (frames < 20 || window < 1 || ref_n < 1 || ref_n > 64) throw app::UsageError("bad --frames, --window or --reference");
  const Model base = app::loadModelFrom(vm);
  Model ref = base;
  ref.physics.substeps = ref_n;
  const auto states = scenarioStates(ref, frames, 3, 0.8);
  auto actionsAt = [&](std::uint32_t f) {
    return std::pair{scenarioAction(base, Scenario::Random, 3, 0, f), scenarioAction(base, Scenario::Random, 3, 1, f)};
  };
  // Hand trajectories of the reference from every 10th state.
  std::vector<std::vector<Eigen::Vector3d>> ref_hands;
  {
    World w(ref);
    for (std::size_t i = 0; i < states.size(); i += 10) {
      w.load(states[i]);
      std::vector<Eigen::Vector3d> hands;
      for (int k = 0; k < window; ++k) {
        const auto [a, b] = actionsAt(w.frame());
        w.step(a, b);
        for (int f = 0; f < 2; ++f)
          for (int h = 0; h < 2; ++h) hands.push_back(w.handPosition(f, h));
      }
      ref_hands.push_back(hands);
    }
  }
  nlohmann::ordered_json json = {{"reference", ref_n}, {"rows", nlohmann::ordered_json::array()}};
  std::printf("substeps vs a %d-substep reference, random scenario at 0.8 m, %d frames, windows of %d frames\n", ref_n, frames,
              window);
  std::printf("%9s %14s %14s %12s %14s %12s\n", "substeps", "hand err p50", "hand err p95", "saturated", "deepest cm",
              "us/frame");
  app::Progress progress("substep counts", counts.size(), app::stderrIsTerminal());
  for (std::size_t ci = 0; ci < counts.size(); ++ci) {
    Model m = base;
    m.physics.substeps = counts[ci];
    std::vector<double> errors;
    World w(m);
    std::size_t wi = 0;
    for (std::size_t i = 0; i < states.size(); i += 10, ++wi) {
      w.load(states[i]);
      double worst = 0;
      for (int k = 0; k < window; ++k) {
        const auto [a, b] = actionsAt(w.frame());
        w.step(a, b);
        for (int f = 0; f < 2; ++f)
          for (int h = 0; h < 2; ++h)
            worst = std::max(worst, (w.handPosition(f, h) - ref_hands[wi][static_cast<std::size_t>(k * 4 + f * 2 + h)]).norm());
      }
      errors.push_back(worst);
    }
    // A free run: saturation, penetration and cost.
    w.load(initialState(m, 0.8));
    int saturated = 0;
    double deepest = 0;
    const double t0 = nowSeconds();
    for (int k = 0; k < frames; ++k) {
      const auto [a, b] = actionsAt(w.frame());
      if (!w.step(a, b).stepped) break;
      saturated += std::max(w.maxJointSpeed(0), w.maxJointSpeed(1)) >= 0.95 * m.physics.max_joint_speed;
      for (const auto& c : w.contacts())
        if (c.fighter_a != c.fighter_b) deepest = std::min(deepest, c.distance);
    }
    const double us = (nowSeconds() - t0) / frames * 1e6;
    const double p50 = quantile(errors, 0.5) * 100, p95 = quantile(errors, 0.95) * 100;
    std::printf("%9d %11.2f cm %11.2f cm %8d/%d %14.2f %12.0f\n", counts[ci], p50, p95, saturated, frames, -deepest * 100, us);
    json["rows"].push_back({{"substeps", counts[ci]},
                            {"hand_error_p50_cm", p50},
                            {"hand_error_p95_cm", p95},
                            {"saturated_frames", saturated},
                            {"deepest_penetration_cm", -deepest * 100},
                            {"us_per_frame", us}});
    progress.update(ci + 1);
  }
  progress.finish();
  if (vm.count("json")) app::writeJson(vm["json"].as<std::string>(), json);
  return 0;
}

}  // namespace kumite::bench
