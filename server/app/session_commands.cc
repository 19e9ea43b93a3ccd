// `odori replay` and `odori session ...`: stored sessions re-run from their journals, checked,
// exported and re-rendered.
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>

#include "common/file_io.h"
#include "renders/chart.h"
#include "server/app/commands.h"
#include "server/app/picture_options.h"
#include "server/app/robot_files.h"
#include "server/evolve/balance_screen.h"
#include "server/evolve/network_scorer.h"
#include "server/session/session_export.h"
#include "server/session/session_replay.h"
#include "server/space/robot_pose.h"
#include "server/space/space_config.h"
#include "server/space/sqlite_store.h"
#include "server/store/sqlite_database.h"

namespace odori::app {
namespace {

struct ReplayArgs {
  std::string db = "odori.sqlite";
  std::string session;
  std::string export_dir;
  bool render = false;
  int workers = 0;
  std::vector<std::string> mesh_paths;
};

// Both criteria of every candidate over the generations, in the style of the paper's Figures
// 12-13; false, and nothing written, before any generation finished (a session closed before
// its first: nothing to draw).
Result<bool> WriteChart(const session::SessionEngine& engine, const std::string& session,
                        const std::filesystem::path& path) {
  static constexpr std::array<std::array<std::uint8_t, 3>, 4> kColours = {
      {{200, 60, 40}, {40, 90, 200}, {40, 150, 70}, {150, 80, 170}}};
  renders::Chart chart;
  chart.title = "session " + session + ": final score of each candidate";
  chart.x_label = "candidate (across generations)";
  chart.y_label = "score";
  const auto series = session::ScoreSeries(engine);
  if (std::none_of(series.begin(), series.end(), [](const auto& s) { return !s.x.empty(); }))
    return false;
  for (std::size_t i = 0; i < series.size(); ++i)
    chart.series.push_back(
        {series[i].criterion, kColours[i % kColours.size()], series[i].x, series[i].y});
  double x = 0.0;
  for (std::size_t g = 0; g < engine.history().size(); ++g) {
    chart.markers.push_back({x + 0.5, "gen " + std::to_string(g)});
    x += static_cast<double>(engine.history()[g].size());
  }
  chart.reference =
      engine.criteria().empty() ? 0.0 : 0.5 * (engine.criteria()[0].min + engine.criteria()[0].max);
  ODORI_ASSIGN_OR_RETURN(image, renders::DrawChart(chart));
  ODORI_TRY(WriteImage(image, renders::ImageFormat::kPng, path.string()));
  return true;
}

// A contact sheet per finished generation, best first, captioned with the fitness.
Result<void> RenderGenerations(const space::DanceSpace& space, const session::SessionEngine& engine,
                               const std::vector<std::string>& mesh_paths,
                               const std::filesystem::path& dir, int workers) {
  ODORI_ASSIGN_OR_RETURN(
      robot, space::LoadRobotContext(space.definition().robot, UrdfOptionsFor(mesh_paths)));
  PrintMeshNotes(robot.meshes);
  ODORI_ASSIGN_OR_RETURN(service, StartService(workers));
  // A routine session's candidates are drawn one routine per row, posture by posture.
  const bool routines = engine.routine_rounds() != nullptr;
  for (std::size_t g = 0; g < engine.history().size(); ++g) {
    std::vector<renders::RenderJob> jobs;
    auto draw = [&](const space::Posture& p, std::string caption) -> Result<void> {
      ODORI_ASSIGN_OR_RETURN(
          q, space::ToConfiguration(space, robot.model, space.PostureRobotValues(p)));
      renders::RenderJob job;
      job.robot_key = space.name();
      job.model = &robot.model;
      job.q = std::move(q);
      job.view.view = renders::View::kThreeQuarter;
      job.view.settings.width = 320;
      job.view.settings.height = 320;
      job.view.caption = std::move(caption);
      job.raw = true;
      jobs.push_back(std::move(job));
      return {};
    };
    for (const session::CandidateResult& r : engine.history()[g]) {
      char caption[96];
      std::snprintf(caption, sizeof caption, "%s  fitness %.2f", r.candidate.c_str(), r.fitness);
      if (!routines) {
        space::Posture p;
        p.elements = r.genome;
        ODORI_TRY(draw(p, caption));
        continue;
      }
      for (std::size_t i = 0; i < r.genome.size(); ++i) {
        const space::Posture* p = space.FindPosture(r.genome[i]);
        if (!p)
          return Fail(r.candidate, "names posture " + std::to_string(r.genome[i]) +
                                       ", which the space does not hold");
        ODORI_TRY(draw(*p, i == 0 ? std::string(caption) : "posture " + std::to_string(p->id)));
      }
    }
    ODORI_ASSIGN_OR_RETURN(
        cells, RenderAll(*service, std::move(jobs), "rendering generation " + std::to_string(g)));
    const auto path = dir / ("generation-" + std::to_string(g) + ".png");
    const int columns = routines && !engine.history()[g].empty()
                            ? static_cast<int>(engine.history()[g].front().genome.size())
                            : 4;
    ODORI_TRY(WriteImage(renders::Grid(cells, columns), renders::ImageFormat::kPng, path.string()));
  }
  return {};
}

int Replay(const ReplayArgs& a, bool verbose) {
  if (!std::filesystem::exists(a.db)) return ReportError(Fail(a.db, "no such database"));
  auto db = store::Database::Open(a.db);
  if (!db.ok()) return ReportError(db.error());
  session::SessionJournal journal(*db);
  auto stored = journal.LoadSession(a.session);
  if (!stored.ok()) return ReportError(stored.error());
  if (!*stored) {
    auto ids = journal.SessionIds();
    std::string known;
    if (ids.ok())
      for (const std::string& id : *ids) known += (known.empty() ? "" : ", ") + id;
    return ReportError(Fail(a.db, "has no session '" + a.session +
                                      "' (it has: " + (known.empty() ? "none" : known) + ")"));
  }
  auto spaces = space::OpenSqliteStore(*db);
  if (!spaces.ok()) return ReportError(spaces.error());
  auto space = (*spaces)->LoadSpace((*stored)->space);
  if (!space.ok()) return ReportError(space.error());
  // A session run with the balance screen replays with the same screen on the same robot.
  // So does one run with a machine evaluator, which learns again as it goes.
  std::unique_ptr<space::RobotContext> robot;
  session::CandidateScreen screen;
  std::shared_ptr<session::MachineScorer> scorer;
  const session::SessionConfig& config = (*stored)->config;
  if (config.balance_check || config.machine.enabled) {
    auto context = space::LoadRobotContext(space->definition().robot);
    if (!context.ok()) return ReportError(context.error());
    robot = std::make_unique<space::RobotContext>(std::move(*context));
  }
  if (config.balance_check) {
    auto made = evolve::StaticBalanceScreen(*space, robot->model);
    if (!made.ok()) return ReportError(made.error());
    screen = std::move(*made);
  }
  if (config.machine.enabled) {
    auto made = evolve::ScorerForSession(*space, robot->model, config);
    if (!made.ok()) return ReportError(made.error());
    scorer = std::move(*made);
  }
  auto replayed = session::Replay(**stored, *space, std::move(screen), std::move(scorer));
  if (!replayed.ok()) {
    std::fprintf(stderr, "odori: replay of %s FAILED: %s\n", a.session.c_str(),
                 replayed.error().ToString().c_str());
    return 1;
  }
  const session::SessionEngine& engine = replayed->engine;
  if (verbose)
    std::printf(
        "replayed %s: %zu commands, %zu events, every digest matches; %s, %zu generations "
        "finished of %d, final digest %s\n",
        a.session.c_str(), (*stored)->commands.size(), replayed->events.size(),
        std::string(session::PhaseName(engine.phase())).c_str(), engine.history().size(),
        engine.config().generations, session::DigestText(engine.Digest()).c_str());
  if (verbose) {
    // The paper's report: the new elements' mean scores per limb.
    for (const session::LimbScores& l : session::NewElementScores(engine)) {
      std::printf("  new elements of %s (%s): %d candidates scored by the panel, %d ratings",
                  l.limb.c_str(), l.title.c_str(), l.candidates, l.human_ratings);
      for (std::size_t c = 0; c < l.mean.size(); ++c)
        std::printf("; %s %.2f", engine.criteria()[c].name.c_str(), l.mean[c]);
      if (l.machine_candidates > 0)
        std::printf("; %d more scored by the machine", l.machine_candidates);
      std::printf("\n");
    }
    // The panel's agreement over the whole session.
    auto stat = [](const std::optional<double>& x) {
      char text[16] = "-";
      if (x) std::snprintf(text, sizeof text, "%.2f", *x);
      return std::string(text);
    };
    for (std::size_t c = 0; c < engine.criteria().size(); ++c) {
      const session::AgreementStatistics s =
          session::AgreementOf(session::SessionRatings(engine, c));
      std::printf(
          "  panel agreement on %s: alpha %s (ordinal %s), ICC(2,k) %s over %zu "
          "candidates every evaluator scored\n",
          engine.criteria()[c].name.c_str(), stat(s.alpha).c_str(), stat(s.alpha_ordinal).c_str(),
          stat(s.icc_average).c_str(), s.icc_candidates);
    }
  }
  if (a.export_dir.empty()) return 0;

  const std::filesystem::path dir(a.export_dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  auto scores = journal.Scores(a.session);
  auto invitations = journal.Invitations();
  if (!scores.ok()) return ReportError(scores.error());
  if (!invitations.ok()) return ReportError(invitations.error());
  if (auto w = WriteFileAtomically(dir / "scores.csv",
                                   session::ScoresCsv(engine.criteria(), *scores, *invitations));
      !w.ok())
    return ReportError(w.error());
  if (auto w =
          WriteFileAtomically(dir / "report.json", session::ReportJson(**stored, engine) + "\n");
      !w.ok())
    return ReportError(w.error());
  auto charted = WriteChart(engine, a.session, dir / "scores.png");
  if (!charted.ok()) return ReportError(charted.error());
  // The machine evaluator as it stands after the last generation, to inspect or reuse.
  const std::string machine =
      engine.machine_scorer() ? engine.machine_scorer()->ToJson() : std::string();
  if (!machine.empty())
    if (auto w = WriteFileAtomically(dir / "machine.json", machine + "\n"); !w.ok())
      return ReportError(w.error());
  std::printf("wrote %s: scores.csv (%zu scores), report.json%s%s\n", dir.c_str(), scores->size(),
              *charted ? ", scores.png" : " (no scores.png: no generation finished)",
              machine.empty() ? "" : ", machine.json");
  if (a.render) {
    if (auto r = RenderGenerations(*space, engine, a.mesh_paths, dir, a.workers); !r.ok())
      return ReportError(r.error());
    std::printf("wrote %s: generation-0..%zu.png\n", dir.c_str(),
                engine.history().empty() ? 0 : engine.history().size() - 1);
  }
  return 0;
}

int ListSessions(const std::string& path) {
  if (!std::filesystem::exists(path)) return ReportError(Fail(path, "no such database"));
  auto db = store::Database::Open(path);
  if (!db.ok()) return ReportError(db.error());
  session::SessionJournal journal(*db);
  auto ids = journal.SessionIds();
  if (!ids.ok()) return ReportError(ids.error());
  if (ids->empty()) std::printf("no sessions in %s\n", path.c_str());
  for (const std::string& id : *ids) {
    auto s = journal.LoadSession(id);
    if (!s.ok() || !*s) continue;
    std::size_t scores = 0;
    for (const auto& e : (*s)->commands)
      scores += std::holds_alternative<session::ScoreCommand>(e.command) ? 1 : 0;
    std::printf(
        "%-6s space %-12s population %d  generations %d  seed %llu  commands %zu  "
        "scores %zu  created %s\n",
        id.c_str(), (*s)->space.c_str(), (*s)->config.population, (*s)->config.generations,
        static_cast<unsigned long long>((*s)->config.seed), (*s)->commands.size(), scores,
        (*s)->created_at.c_str());
  }
  return 0;
}

void AddReplayOptions(CLI::App* cmd, ReplayArgs* a) {
  cmd->add_option("session", a->session, "session id (see 'odori session list')")->required();
  cmd->add_option("--db", a->db, "SQLite database file")
      ->envname("ODORI_DB")
      ->capture_default_str();
  cmd->add_flag("--render", a->render, "also draw each generation as a contact sheet");
  cmd->add_option("--workers", a->workers, "render threads (0: one per core)");
  AddMeshPathOption(cmd, &a->mesh_paths);
}

}  // namespace

void AddSessionCommands(CLI::App& app, Action* action) {
  auto replay = std::make_shared<ReplayArgs>();
  CLI::App* r = app.add_subcommand(
      "replay", "re-run a stored session from its journal and seed, checking every digest");
  AddReplayOptions(r, replay.get());
  r->add_option("--export", replay->export_dir,
                "write scores.csv, report.json and scores.png into this folder");
  r->callback([replay, action] { *action = [replay] { return Replay(*replay, true); }; });

  CLI::App* session = app.add_subcommand("session", "stored scoring sessions");
  session->require_subcommand(1);
  auto db = std::make_shared<std::string>("odori.sqlite");
  CLI::App* list = session->add_subcommand("list", "the sessions in a database");
  list->add_option("--db", *db, "SQLite database file")->envname("ODORI_DB")->capture_default_str();
  list->callback([db, action] { *action = [db] { return ListSessions(*db); }; });

  auto exported = std::make_shared<ReplayArgs>();
  CLI::App* e = session->add_subcommand(
      "export", "replay a session, then write its raw scores (CSV), report (JSON) and chart (PNG)");
  AddReplayOptions(e, exported.get());
  e->add_option("--out,-o", exported->export_dir, "folder to write into")->required();
  e->callback([exported, action] { *action = [exported] { return Replay(*exported, false); }; });
}

}  // namespace odori::app
