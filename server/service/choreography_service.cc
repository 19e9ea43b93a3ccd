#include "server/service/choreography_service.h"

#include "common/utc_time.h"
#include "renders/render_service.h"
#include "server/service/candidate_pictures.h"
#include "server/service/http_handlers.h"
#include "server/service/invitations.h"
#include "server/service/loaded_spaces.h"
#include "server/service/music_library.h"
#include "server/service/request_router.h"
#include "server/service/routine_showcase.h"
#include "server/service/server_work.h"
#include "server/service/session_host.h"
#include "server/service/task_thread.h"
#include "server/service/tokens.h"
#include "server/space/sqlite_store.h"

namespace odori::service {

ChoreographyService::ChoreographyService(Options options, Post post)
    : options_(std::move(options)), completions_(std::move(post)) {}

ChoreographyService::~ChoreographyService() {
  learner_.reset();   // a lesson under way finishes; its result is not journaled
  exporter_.reset();  // an export under way finishes; its reply goes nowhere
  host_.reset();      // everything submitted is written first
  showcase_.reset();  // it draws through the renderers
  renders_.reset();
}

Result<std::unique_ptr<ChoreographyService>> ChoreographyService::Start(Options options,
                                                                        Post post) {
  if (options.operator_token.size() < 16)
    return Error{"operator token", "must be at least 16 characters (128 bits when random)"};
  std::unique_ptr<ChoreographyService> s(new ChoreographyService(std::move(options), post));
  const Options& o = s->options_;
  s->invitations_ = std::make_unique<Invitations>(HashToken(o.operator_token));
  // The service thread's connection, the writer's, and the exporter's.
  ODORI_ASSIGN_OR_RETURN(read_db, store::Database::Open(o.db));
  ODORI_ASSIGN_OR_RETURN(read_spaces, space::OpenSqliteStore(read_db));
  robot::UrdfOptions urdf;
  urdf.mesh_paths = o.mesh_paths;
  s->spaces_ = std::make_unique<LoadedSpaces>(std::move(read_spaces), std::move(urdf));
  s->music_ = std::make_unique<MusicLibrary>(o.music_dir);
  ODORI_ASSIGN_OR_RETURN(write_db, store::Database::Open(o.db));
  ODORI_ASSIGN_OR_RETURN(write_spaces, space::OpenSqliteStore(write_db));
  s->host_ = std::make_unique<SessionHost>(read_db, write_db, std::move(write_spaces), *s->spaces_,
                                           s->completions_, s->metrics_);
  s->learner_ = std::make_unique<TaskThread>();
  ODORI_ASSIGN_OR_RETURN(export_db, store::Database::Open(o.db));
  auto export_journal = std::make_unique<session::SessionJournal>(export_db);
  s->exporter_ = std::make_unique<TaskThread>();
  // Every stored session and invitation, before anything is served.
  ODORI_TRY(s->host_->Recover());
  ODORI_ASSIGN_OR_RETURN(invitations, s->host_->StoredInvitations());
  s->invitations_->Load(std::move(invitations));
  if (o.render_workers > 0) {
    auto renders = renders::RenderService::Start({o.render_workers, 128u << 20});
    if (!renders.ok()) return renders.error();
    s->renders_ = std::move(*renders);
  }
  s->showcase_ = std::make_unique<RoutineShowcase>(s->renders_.get(), 360, 360, 12.0);
  s->pictures_ = std::make_unique<CandidatePictures>(s->renders_.get(), *s->showcase_,
                                                     s->completions_, s->metrics_, o.image_width,
                                                     o.image_height, o.image_view, s->music_.get());
  s->work_ = std::make_unique<ServerWork>(*s->host_, *s->pictures_, *s->showcase_, *s->learner_,
                                          s->completions_, s->metrics_);
  s->http_ = std::make_unique<HttpHandlers>(
      HttpHandlers::Parts{*s->invitations_, *s->host_, *s->spaces_, *s->pictures_, *s->showcase_,
                          s->renders_.get(), *s->exporter_, s->completions_, s->metrics_},
      std::move(export_journal), o.server_name);
  s->router_ = std::make_unique<RequestRouter>(
      RequestRouter::Settings{o.limits, o.server_name, o.public_url},
      RequestRouter::Parts{*s->invitations_, *s->host_, *s->spaces_, *s->work_, s->metrics_,
                           *s->music_});
  s->work_->ResumeAll();
  return s;
}

void ChoreographyService::OnOpen(const std::shared_ptr<ClientLink>& link) { router_->OnOpen(link); }

void ChoreographyService::OnFrame(const std::shared_ptr<ClientLink>& link, std::string_view frame) {
  router_->OnFrame(link, frame);
}

void ChoreographyService::OnBinaryFrame(const std::shared_ptr<ClientLink>& link) {
  router_->OnBinaryFrame(link);
}

void ChoreographyService::OnOversizeFrame(const std::shared_ptr<ClientLink>& link) {
  router_->OnOversizeFrame(link);
}

void ChoreographyService::OnClose(const std::shared_ptr<ClientLink>& link) {
  router_->OnClose(link);
}

void ChoreographyService::GetRender(std::string_view token, std::string_view id,
                                    std::string_view format, const PictureQuery& query,
                                    std::function<void(HttpReply)> done) {
  http_->GetRender(token, id, format, query, std::move(done));
}

void ChoreographyService::GetRoutine(std::string_view token, std::string_view space,
                                     std::string_view routine, std::string_view file,
                                     std::function<void(HttpReply)> done) {
  http_->GetRoutine(token, space, routine, file, std::move(done));
}

void ChoreographyService::GetExport(std::string_view token, std::string_view session,
                                    std::string_view file, std::function<void(HttpReply)> done) {
  http_->GetExport(token, session, file, std::move(done));
}

HttpReply ChoreographyService::Health() const { return http_->Health(); }

HttpReply ChoreographyService::MetricsPage() const { return http_->MetricsPage(); }

void ChoreographyService::Flush() { host_->Flush(); }

std::size_t ChoreographyService::session_count() const { return host_->sessions().size(); }

const std::vector<Error>& ChoreographyService::recovery_problems() const {
  return host_->recovery_problems();
}

Result<std::string> ChoreographyService::PrepareDemo(const std::string& evaluator_name) {
  ODORI_ASSIGN_OR_RETURN(sid, host_->EnsureDemoSession());
  const std::string token = NewToken();
  session::Invitation invitation{"e" + NewId(),    sid,   evaluator_name,
                                 HashToken(token), false, UtcTimestampNow()};
  ODORI_TRY(host_->StoreInvitationNow(invitation));
  invitations_->Admit(invitation);
  return options_.public_url + "/?token=" + token;
}

}  // namespace odori::service
