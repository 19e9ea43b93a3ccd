// `odori compose`: a routine composed from the space's scored postures. Sarsa learns the value
// of moving from one posture to the next (rewards: the next posture's aesthetic score, less a
// cost for large moves), Softmax selection composes the routine, Bullet checks that the robot
// stays up dancing it, and the routine joins the space (DC), ready for `odori play` and
// `odori space export-routine`.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "server/app/commands.h"
#include "server/app/played_routine.h"
#include "server/app/space_access.h"
#include "server/learn/routine_learning.h"
#include "server/learn/routine_variety.h"
#include "server/session/routine_rounds.h"
#include "server/space/robot_pose.h"
#include "sim/playback/plan_and_play.h"

namespace odori::app {
namespace {

struct ComposeArgs {
  SpaceTarget target;
  std::string name;
  space::PostureId from = 0;
  int length = 8;
  double tau = 0.2;
  double alpha = 0.1;
  double gamma = 0.9;
  int episodes = 400;
  std::uint64_t seed = 1;
  double step = 1.0;        ///< seconds from one posture to the next
  double smoothness = 0.5;  ///< weight of the move's size in the reward
  bool check = true;
  bool keep_if_it_falls = false;
  double repeat_cost = learn::kDefaultRepeatCost;
  int repeat_window = learn::kDefaultRepeatWindow;
};

int RunCompose(const ComposeArgs& a) {
  auto o = OpenSpace(a.target);
  if (!o.ok()) return ReportError(o.error());
  space::DanceSpace& s = *o->space;
  if (s.FindRoutine(a.name))
    return ReportError(Fail("--name " + a.name, "the space already has a routine of that name"));
  // The postures to choose among: those with an aesthetic score (the best of each session),
  // and where the routine starts.
  const space::Posture* start = a.from ? s.FindPosture(a.from) : nullptr;
  if (a.from && !start)
    return ReportError(Fail("--from", "the space has no posture " + std::to_string(a.from)));
  for (const space::Posture& p : s.postures())
    if (!start && p.demonstration != 0) start = &p;
  if (!start) return ReportError(Fail("space " + s.name(), "has no learned posture to start from"));
  std::map<learn::PostureKey, const space::Posture*> by_key;
  std::vector<learn::PostureKey> keys;
  for (const space::Posture& p : s.postures())
    if (p.aesthetic && p.id != start->id) {
      keys.push_back(p.id);
      by_key[p.id] = &p;
    }
  if (keys.size() < 2)
    return ReportError(Fail("space " + s.name(),
                            "has " + std::to_string(keys.size()) +
                                " scored posture(s): a routine needs at least two (a finished "
                                "session leaves its best postures scored)"));
  by_key[start->id] = start;
  std::vector<space::PostureId> all(keys.begin(), keys.end());
  all.push_back(start->id);
  const session::PostureMoves moves(s, all, a.smoothness);
  const learn::StepReward reward = [&](learn::PostureKey from, learn::PostureKey to) {
    return moves.Reward(from, to);
  };
  learn::RoutineLearning settings;
  settings.sarsa = {a.alpha, a.gamma};
  settings.routine.length = a.length;
  settings.routine.tau = a.tau;
  settings.routine.repeat_cost = a.repeat_cost;
  settings.routine.repeat_window = a.repeat_window;
  settings.episodes = a.episodes;
  settings.seed = a.seed;
  const learn::LearnedRoutine learned = learn::LearnAndCompose(start->id, keys, reward, settings);

  std::printf(
      "composed %s from %zu scored postures (Sarsa alpha %g, gamma %g, %d episodes; "
      "Softmax tau %g; seed %llu): mean reward per step %.3f over the first tenth of the "
      "episodes, %.3f over the last\n",
      a.name.c_str(), keys.size(), a.alpha, a.gamma, a.episodes, a.tau,
      static_cast<unsigned long long>(a.seed), learned.first_return, learned.last_return);
  space::Routine routine;
  routine.id = s.NextId();
  routine.name = a.name;
  for (std::size_t i = 0; i < learned.postures.size(); ++i) {
    const space::Posture& p = *by_key.at(learned.postures[i]);
    routine.steps.push_back({p.id, a.step * static_cast<double>(i + 1)});
    std::printf("  %5.1f s  posture %lld %-24s", routine.steps.back().time,
                static_cast<long long>(p.id), p.name.c_str());
    if (p.aesthetic) std::printf(" score %.2f", *p.aesthetic);
    if (i > 0)
      std::printf("  reward %.3f  Q %.3f", learned.rewards[i - 1],
                  learned.table.Q(learned.postures[i - 1], learned.postures[i]));
    std::printf("\n");
  }
  // Variety, beside the rewards: how many postures, how often it comes back, how moves differ.
  const learn::RoutineVariety variety = learn::MeasureVariety(
      learned.postures,
      [&](learn::PostureKey from, learn::PostureKey to) { return moves.MoveSize(from, to); });
  std::printf(
      "  variety: %d distinct postures of %d, %d repeat(s); moves %.3f +- %.3f (RMS of "
      "domain-scaled joint values); repeat cost %g over the last %d postures\n",
      variety.distinct, variety.postures, variety.repeats, variety.move_mean, variety.move_spread,
      a.repeat_cost, a.repeat_window);

  if (a.check) {
    // Danced in Bullet with the default plan (compensation on) before it is kept.
    auto keyposes = space::RoutineKeyposes(s, o->robot->model, routine);
    if (!keyposes.ok()) return ReportError(keyposes.error());
    const std::vector<robot::Keypose> timed = *keyposes;
    auto played = playback::PlanAndPlay(o->robot->model, std::move(*keyposes), {}, {});
    if (!played.ok()) return ReportError(played.error());
    const playback::PlaybackReport& p = played->report;
    std::printf("  in Bullet: %s\n", DanceFitLine(FitToMusic(*played, {}, timed)).c_str());
    if (p.fell || p.exploded) {
      std::printf("  in Bullet: FELL at %.2f s (%s)\n", p.fall_time,
                  p.exploded ? "the simulation blew up" : p.fall_reason.c_str());
      if (!a.keep_if_it_falls) {
        std::fprintf(stderr,
                     "odori: %s was not stored: the robot falls dancing it (try another --seed, "
                     "a longer --step, or --keep-if-it-falls)\n",
                     a.name.c_str());
        return 3;
      }
    } else {
      std::printf("  in Bullet: stayed up (min COM margin %.1f mm)\n", 1000.0 * p.min_com_margin);
    }
  }
  s.AddRoutine(routine);
  auto saved = o->store->Save(s);
  if (!saved.ok()) return ReportError(saved.error());
  std::printf(
      "stored routine %s (%zu postures) in %s: odori play %s; odori space export-routine "
      "%s --out %s.motion\n",
      a.name.c_str(), routine.steps.size(), a.target.db.c_str(), a.name.c_str(), a.name.c_str(),
      a.name.c_str());
  return 0;
}

}  // namespace

void AddComposeCommands(CLI::App& app, Action* action) {
  auto args = std::make_shared<ComposeArgs>();
  auto* cmd = app.add_subcommand(
      "compose",
      "compose a routine from the scored postures (Sarsa + Softmax), check it in Bullet, store it");
  AddTargetOptions(cmd, &args->target);
  cmd->add_option("--name", args->name, "the new routine's name")->required();
  cmd->add_option("--from", args->from, "posture it starts from (default: the first learned)");
  cmd->add_option("--length", args->length, "Y: postures in the routine, the start included")
      ->check(CLI::Range(2, 200))
      ->capture_default_str();
  cmd->add_option("--tau", args->tau, "Softmax temperature (low: greedy, high: explores)")
      ->check(CLI::Range(1e-3, 100.0))
      ->capture_default_str();
  cmd->add_option("--alpha", args->alpha, "Sarsa learning rate")
      ->check(CLI::Range(1e-4, 1.0))
      ->capture_default_str();
  cmd->add_option("--gamma", args->gamma, "Sarsa discount")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--episodes", args->episodes, "routines learned from before composing")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "random seed")->capture_default_str();
  cmd->add_option("--step", args->step, "seconds from one posture to the next")
      ->check(CLI::Range(0.2, 10.0))
      ->capture_default_str();
  cmd->add_option("--smoothness", args->smoothness, "how much a large move costs in the reward")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--repeat-cost", args->repeat_cost,
                  "taken off a posture's value when the routine danced it within the last "
                  "--repeat-window postures (0: Sarsa's values alone)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--repeat-window", args->repeat_window,
                  "how many of the routine's last postures count as recent")
      ->check(CLI::Range(1, 200))
      ->capture_default_str();
  cmd->add_flag("!--no-check", args->check, "do not dance it in Bullet before storing it");
  cmd->add_flag("--keep-if-it-falls", args->keep_if_it_falls, "store it even if the robot falls");
  cmd->callback([=] { *action = [=] { return RunCompose(*args); }; });
}

}  // namespace odori::app
