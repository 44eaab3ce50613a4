// The planner. Parameters live in two spaces: plan space (radians, seconds) and the
// normalized space CMA-ES searches, where every coordinate is divided by its σ (σ_Pose for
// joint targets, σ_time for knot intervals), so one step size fits all 51 coordinates.

#include "kumite/control/planner.h"

#include <chrono>
#include <cmath>

#include "kumite/control/aim.h"
#include "kumite/control/cmaes.h"

namespace kumite {
namespace {

constexpr int kBlock = kActuatedDof + 1;
constexpr double kExploded = 1e12;

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

struct Planner::Impl {
  const Model& model;
  int fighter;
  ThreadPool& pool;
  std::uint64_t seed;
  CostModel costs;
  PlanTiming timing;
  int points, dim, horizon_frames;
  Eigen::VectorXd scale;
  Model rollout_model;  // the model with the planner's own substeps and solver iterations; the worlds use it
  std::vector<std::unique_ptr<World>>
      worlds;  // one per worker; the opponent follows a track in them unless [planner] rollout_opponent = simulate
  std::unique_ptr<World> predictor;  // simulates both fighters once per frame to record the opponent's track
  std::optional<Cmaes> cma;
  std::optional<Plan> best;
  FighterTasks last_tasks{};

  Impl(const Model& m, int f, ThreadPool& p, std::uint64_t s)
      : model(m),
        fighter(f),
        pool(p),
        seed(s),
        costs(m),
        points(m.paper.n_spline_points),
        dim(points * kBlock),
        rollout_model(m) {
    rollout_model.physics.substeps = m.planner.rollout_substeps;
    rollout_model.physics.solver_iterations = m.planner.rollout_solver_iterations;
    timing.dt = m.paper.dt;
    timing.min_interval = m.planner.min_interval;
    timing.max_interval = m.planner.max_interval;
    horizon_frames = static_cast<int>(
        std::lround(m.planner.rollout_horizon / m.paper.dt));  // the paper's τ_Horizon unless [rollouts] says less
    scale.resize(dim);
    for (int k = 0; k < points; ++k) {
      scale.segment(Eigen::Index{k} * kBlock, kActuatedDof).setConstant(m.paper.sigma_pose);
      scale[Eigen::Index{k} * kBlock + kActuatedDof] = m.planner.sigma_time;
    }
    const int track_fighter = m.planner.rollout_opponent_track ? 1 - f : -1;
    const WorldDef def{track_fighter, track_fighter >= 0 && m.planner.rollout_needed_pairs};
    for (int w = 0; w < pool.size(); ++w) worlds.push_back(std::make_unique<World>(rollout_model, def));
    if (track_fighter >= 0) predictor = std::make_unique<World>(rollout_model);
  }

  // CMA-ES sees the whole population (λ = n_population): its own samples plus the
  // injected ones, as Hansen's injection scheme intends. [planner] cmaes_rate_scale
  // multiplies the learning rates in use (sep-CMA's with the diagonal covariance).
  CmaesParams cmaParams() const {
    CmaesParams p;
    p.lambda = population();
    p.diagonal = model.planner.cmaes_diagonal;
    p.rate_scale = model.planner.cmaes_rate_scale;
    return p;
  }

  // Candidates per generation: the paper's n_Population unless the [rollouts] configuration runs fewer.
  int population() const { return model.planner.rollout_population; }

  Cmaes makeCma(const Eigen::VectorXd& mean_params) const {
    return Cmaes(mean_params.cwiseQuotient(scale), model.planner.cmaes_sigma_null, cmaParams());
  }

  // A hand with a new task is a new search problem: the CMA-ES step size restarts at the
  // task kind's σ, and for a punch or a move the mean of that arm's coordinates moves to its
  // pose in `default_params` (aimed or reaching); C and the paths carry over.
  void restartOnNewTask(const FighterTasks& tasks, const Eigen::VectorXd& default_params) {
    if (tasks == last_tasks) return;
    double sigma = 0;
    Eigen::VectorXd mean = cma->mean();
    bool moved = false;
    for (std::size_t h = 0; h < 2; ++h) {
      const Task& t = tasks[h];
      if (t == last_tasks[h]) continue;
      sigma = std::max(sigma, t.kind == TaskKind::Punch  ? model.planner.cmaes_sigma_punch
                              : t.kind == TaskKind::Move ? model.planner.cmaes_sigma_move
                                                         : model.planner.cmaes_sigma_null);
      if (t.kind == TaskKind::Null) continue;
      for (std::size_t b = 0; b < model.bones.size(); ++b) {
        if (costs.arm_side[b] != static_cast<int>(h)) continue;
        const Bone& bone = model.bones[b];
        for (int k = 0; k < points; ++k)
          for (int d = 0; d < actuatedDof(bone.joint); ++d) {
            const int i = k * kBlock + bone.first_dof + d;
            mean[i] = default_params[i] / scale[i];
          }
        moved = true;
      }
    }
    // One step size serves both arms: a new task on one hand (an AI's block or cover moves
    // its target every few frames) must not shrink the search of the other hand's punch
    // under way (kumite-bench ai, one match a side: with cmaes_sigma_move 0.03 and no such
    // floor the levels no longer ordered, level 2 against level 1 31:31 where 0.1 gave 96:22).
    for (std::size_t h = 0; h < 2 && sigma > 0; ++h)
      if (tasks[h] == last_tasks[h] && tasks[h].kind == TaskKind::Punch) sigma = std::max(sigma, cma->sigma());
    last_tasks = tasks;
    if (moved) cma->setMean(mean);
    if (sigma > 0) cma->setSigma(sigma);
  }

  Plan::Targets startTargets(const MatchState& s) const {
    return s.fighters[static_cast<std::size_t>(fighter)].action.targetsRadians();
  }

  // Carries the plan and the CMA-ES distribution one frame forward.
  void shiftForward(const MatchState& s) {
    const Plan::Targets start = startTargets(s);
    if (!best) {
      best = Plan::constant(model.guardTargets(), points, model.paper.tau_horizon, timing);
      best = Plan::fromParams(start, best->params(), timing);
      cma = makeCma(best->params());
      return;
    }
    best = Plan::fromParams(start, best->shifted().params(), timing);
    Eigen::VectorXd mean = cma->mean().cwiseProduct(scale);
    const std::vector<int> source = shiftParams(mean, timing, points);
    cma->setMean(mean.cwiseQuotient(scale));
    bool moved = false;
    for (int b = 0; b < points; ++b) moved |= source[static_cast<std::size_t>(b)] != b;
    if (!moved) return;
    // Blocks moved down one place: move the covariance with them; the repeated last block
    // starts fresh (unit variance in normalized space, uncorrelated).
    const Eigen::MatrixXd& c = cma->covariance();
    Eigen::MatrixXd out = Eigen::MatrixXd::Identity(dim, dim);
    for (int a = 0; a + 1 < points; ++a)
      for (int b = 0; b + 1 < points; ++b)
        out.block(Eigen::Index{a} * kBlock, Eigen::Index{b} * kBlock, kBlock, kBlock) =
            c.block(Eigen::Index{source[static_cast<std::size_t>(a)]} * kBlock,
                    Eigen::Index{source[static_cast<std::size_t>(b)]} * kBlock, kBlock, kBlock);
    if (model.planner.cmaes_diagonal) out = Eigen::MatrixXd(out.diagonal().asDiagonal());
    cma->setCovariance(out);
  }

  // The opponent's action in rollout frame `i`: its shared plan, then its last targets held.
  static const Action& opponentAction(const MatchState& s, int opp, const std::vector<Action>& opponent, int i) {
    if (opponent.empty()) return s.fighters[static_cast<std::size_t>(opp)].action;
    return opponent[std::min<std::size_t>(static_cast<std::size_t>(i), opponent.size() - 1)];
  }

  // The opponent's motion over the horizon, predicted once: both fighters simulated, the
  // opponent by its shared plan then held targets, this fighter by `own` (the shifted best).
  std::shared_ptr<const FighterTrack> predictOpponent(const MatchState& s, const Plan& own, BodyCommand body,
                                                      const std::vector<Action>& opponent, double& physics_ms) const {
    World& w = *predictor;
    w.load(s);
    w.recordTrack(1 - fighter);
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < horizon_frames; ++i) {
      const Action a = own.actionForFrame(i, body);
      const Action& opp = opponentAction(s, 1 - fighter, opponent, i);
      if (!(fighter == 0 ? w.step(a, opp) : w.step(opp, a)).stepped) break;
    }
    physics_ms += msSince(t0);
    return std::make_shared<const FighterTrack>(w.takeTrack());
  }

  double rollout(World& w, const MatchState& s, const Plan& plan, const FighterTasks& tasks, BodyCommand body,
                 const std::vector<Action>& opponent, double& physics_ms, bool& exploded) const {
    w.load(s);
    RolloutMemory memory;
    double total = 0;
    int visited = 0, saturated = 0;
    exploded = false;
    for (int i = 0; i < horizon_frames; ++i) {
      const Action own = plan.actionForFrame(i, body);
      const Action& opp = opponentAction(s, 1 - fighter, opponent, i);
      const auto t0 = std::chrono::steady_clock::now();
      const FrameEvents ev = fighter == 0 ? w.step(own, opp) : w.step(opp, own);
      physics_ms += msSince(t0);
      if (!ev.stepped) break;
      const double c = stateCost(costs, w, fighter, tasks, ev, memory).total();
      saturated += w.maxJointSpeed(fighter) >= 0.999 * model.physics.max_joint_speed;
      if (!std::isfinite(c) || saturated >= model.planner.explode_frames) {
        exploded = true;
        return kExploded;
      }
      total += c;
      ++visited;
    }
    return visited ? total / visited : 0.0;
  }

  PlanResult plan(const MatchState& s, const FighterTasks& given, BodyCommand body, const std::vector<Action>& opponent,
                  const PlanBudget& budget) {
    const auto t0 = std::chrono::steady_clock::now();
    // The tasks active at the frame planned from: a rollout pursues them over the whole
    // horizon (the paper: the controller plans to complete the current task) rather than
    // anticipating their expiry, which made the hand leave a Move target before τ_MaxTask.
    const FighterTasks tasks = costs.lifecycle.activeAt(given, s.frame);
    shiftForward(s);
    // The default pose: the guard, with the arms of hands with tasks posed for them
    // (control/aim.h).
    worlds[0]->load(s);
    const Eigen::VectorXd default_params =
        Plan::constant(taskDefaultPose(*worlds[0], fighter, tasks), points, model.paper.tau_horizon, timing).params();
    restartOnNewTask(tasks, default_params);
    const Plan::Targets start = startTargets(s);
    const Plan shifted_best = *best;
    const Eigen::VectorXd best_params = shifted_best.params();
    const int lambda = population();
    PlanResult r;
    double best_cost = kExploded * 10;
    Plan best_plan = shifted_best;
    std::vector<double> physics(static_cast<std::size_t>(pool.size()), 0.0);
    if (predictor) {
      const auto track = predictOpponent(s, shifted_best, body, opponent, physics[0]);
      for (auto& w : worlds) w->followTrack(track);
    }
    for (int g = 0; g < std::max(1, budget.generations); ++g) {
      // Population: the shifted best itself (in the first generation, or in every one with
      // [planner] inject_shifted_best = every), n_last_best around it, n_default_pose around
      // the guard, the rest from CMA-ES.
      std::vector<Eigen::VectorXd> x;  // plan space
      std::vector<bool> injected;
      auto rngFor = [&](int i) { return Rng(seed, s.frame, g, i); };
      if (g == 0 || model.planner.inject_shifted_best_every) {
        x.push_back(best_params);
        injected.push_back(true);
      }
      for (int k = 0; k < model.paper.n_last_best + model.paper.n_default_pose; ++k) {
        Rng rng = rngFor(static_cast<int>(x.size()));
        const Eigen::VectorXd& mean = k < model.paper.n_last_best ? best_params : default_params;
        // The first default-pose candidate of the first generation is the pose itself.
        if (g == 0 && k == model.paper.n_last_best)
          x.push_back(mean);
        else
          x.push_back(mean + standardNormal(rng, dim).cwiseProduct(scale));
        injected.push_back(true);
      }
      const int first_cma = static_cast<int>(x.size());
      for (const auto& z : cma->ask(lambda - first_cma, [&](int i) { return rngFor(first_cma + i); })) {
        x.push_back(z.cwiseProduct(scale));
        injected.push_back(false);
      }
      std::vector<double> cost(x.size());
      std::vector<char> blew(x.size(), 0);
      pool.parallelFor(static_cast<int>(x.size()), [&](int worker, int i) {
        const auto ui = static_cast<std::size_t>(i);
        bool exploded = false;
        const Plan p = Plan::fromParams(start, x[ui], timing);
        cost[ui] = rollout(*worlds[static_cast<std::size_t>(worker)], s, p, tasks, body, opponent,
                           physics[static_cast<std::size_t>(worker)], exploded);
        blew[ui] = exploded;
      });
      for (std::size_t i = 0; i < x.size(); ++i) {
        r.exploded += blew[i];
        if (cost[i] < best_cost) {
          best_cost = cost[i];
          best_plan = Plan::fromParams(start, x[i], timing);
        }
      }
      r.rollouts += static_cast<int>(x.size());
      std::vector<Eigen::VectorXd> xn;
      for (const auto& v : x) xn.push_back(v.cwiseQuotient(scale));
      cma->tell(xn, cost, injected);
      r.generations = g + 1;
      if (budget.wall_cap_ms > 0 && msSince(t0) >= budget.wall_cap_ms) break;
    }
    best = best_plan;
    r.cost = best_cost;
    r.action = best->actionForFrame(0, body);
    for (double p : physics) r.physics_ms += p;
    r.ms = msSince(t0);
    return r;
  }
};

Planner::Planner(const Model& model, int fighter, ThreadPool& pool, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(model, fighter, pool, seed)) {}
Planner::~Planner() = default;

PlanResult Planner::plan(const MatchState& state, const FighterTasks& tasks, BodyCommand body,
                         const std::vector<Action>& opponent, const PlanBudget& budget) {
  return impl_->plan(state, tasks, body, opponent, budget);
}

Action Planner::skip(const MatchState& state, BodyCommand body) {
  impl_->shiftForward(state);
  return impl_->best->actionForFrame(0, body);
}

std::vector<Action> Planner::prediction(int frames, BodyCommand body) const {
  std::vector<Action> out;
  if (!impl_->best) return out;
  // Entry i - 1 is the action for frame start + i: the spline at (i + 1)·dt, the end of that
  // frame. The prediction begins at the start of frame start + 1 (τ = dt) and reaches exactly
  // τ_OpponentHorizon past it: the last entry, which the opponent then holds, is the spline at
  // dt + τ_OpponentHorizon (0.15 s = 4.5 frames: the 5th entry is taken half-way through its
  // frame, not at its end).
  const double dt = impl_->model.paper.dt, end = dt + impl_->model.paper.tau_opponent_horizon;
  for (int i = 1; i <= frames; ++i) out.push_back(Action::fromTargets(impl_->best->at(std::min((i + 1) * dt, end)), body));
  return out;
}

int Planner::opponentFrames() const {
  return static_cast<int>(std::ceil(impl_->model.paper.tau_opponent_horizon / impl_->model.paper.dt - 1e-9));
}

const Plan& Planner::best() const {
  if (!impl_->best)
    impl_->best = Plan::constant(impl_->model.guardTargets(), impl_->points, impl_->model.paper.tau_horizon, impl_->timing);
  return *impl_->best;
}

double Planner::stepSize() const { return impl_->cma ? impl_->cma->sigma() : 0.0; }

void Planner::reset() {
  impl_->best.reset();
  impl_->cma.reset();
  impl_->last_tasks = {};
}

}  // namespace kumite
