#pragma once
// `kumite-bench planner`, `kumite-bench quality`, `kumite-bench tradeoff` and `kumite-bench ai`.

#include <boost/program_options.hpp>
#include <string>
#include <vector>

#include "kumite/control/thread_pool.h"
#include "kumite/sim/model.h"

namespace kumite::bench {

/// Adds --rollouts NAME (a [rollouts NAME] configuration instead of [planner] rollouts).
void addRolloutsOption(boost::program_options::options_description& opts);
/// The model from --data, with the --rollouts configuration if given (a UsageError names
/// the configurations there are if it is not one of them).
Model loadModelWithRollouts(const boost::program_options::variables_map& vm);

/// Planning times of one planner (a right-hand / left-hand punch sequence against a passive
/// guard at 0.75 m, the paper's budget): ms per planning frame, and what they were spent on.
struct PlannerTiming {
  int threads = 0;
  std::vector<double> ms;  ///< per planning frame
  double generations = 0, rollouts_per_s = 0, physics_share = 0;
  double meanMs() const;
};
/// Times `frames` planning frames of one planner on `threads` threads.
PlannerTiming timePlanner(const Model& m, int threads, int frames);
/// How a local match schedules its two planners (LocalSessionConfig).
enum class Schedule {
  OneAfterTheOther,  ///< side_by_side off: each planner's rollouts on all the threads in turn
  SideBySideSplit,   ///< side by side, each planner on its own half of the threads
  SideBySideShared,  ///< side by side, both planners' rollouts sharing all the threads (the game's)
};
/// Wall ms per frame of a headless local match (AI level 3 against level 3, both planners
/// every frame, generations counted) on `threads` threads, the planners scheduled by
/// `schedule`: `frames` frames. `cpu_ms`, if given, gets the process's CPU ms per frame (all
/// threads: what the two planners cost whatever the machine's load, which wall time is not).
std::vector<double> timeLocalMatch(const Model& m, int threads, Schedule schedule, int frames, double* cpu_ms = nullptr);

/// What kumite-bench quality measures, for one model beside a reference model. Against the
/// blocking AI a trial has two planners, so it is measured both ways: this model's punches
/// against the reference's blocking AI (a higher rate: it punches better), and the reference's
/// punches against this model's blocking AI (a lower rate: it blocks better).
struct QualitySummary {
  double move_median_cm = 0, move_p90_cm = 0;
  double passive_rate = 0, blocking_rate = 0;      ///< this model's punches: passive guard, the reference's blocking AI
  double passive_frames = 0, blocking_frames = 0;  ///< median frames to the hit
  double let_through_rate = 0;                     ///< the reference's punches scoring against this model's blocking AI
};
/// Runs `trials` trials of each task (move, punch vs the passive guard, punch vs the
/// reference's blocking AI, the reference's punch vs this model's blocking AI; `m` and
/// `reference` are told apart by their [planner] rollouts name).
QualitySummary measureQuality(const Model& m, const Model& reference, ThreadPool& pool, int trials);

/// Planning time per frame at the paper's budget on 1 and 2 threads, and what it allows.
int runPlannerBench(const std::vector<std::string>& args);
/// Move and Punch quality over seeded trials (passive guard and blocking AI).
int runQualityBench(const std::vector<std::string>& args);
/// Speed and quality of every [rollouts] configuration side by side.
int runTradeoffBench(const std::vector<std::string>& args);
/// Round robin of the AI levels.
int runAiBench(const std::vector<std::string>& args);

}  // namespace kumite::bench
