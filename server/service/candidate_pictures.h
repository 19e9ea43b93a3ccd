#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"
#include "server/service/completion_queue.h"
#include "server/service/http_reply.h"
#include "server/service/metrics.h"
#include "server/service/music_library.h"
#include "server/service/routine_showcase.h"
#include "server/service/session_host.h"
#include "server/session/evolution.h"

namespace odori::renders {
class RenderService;
enum class View;
}  // namespace odori::renders

namespace odori::service {

/// Limits of a picture's side asked for in its URL (`?w=`, `?h=`), in pixels.
inline constexpr int kMinPictureSide = 128;
inline constexpr int kMaxPictureSide = 1600;

/// A posture picture's size in pixels.
struct PictureSize {
  int width = 0;
  int height = 0;
};

/// What a picture's URL asks for beyond which picture: `?view=`, `?w=`, `?h=` and `?frame=`
/// (a candidate whose framing the base posture takes), each empty when not given.
struct PictureQuery {
  std::string view;
  std::string width;
  std::string height;
  std::string frame;
};

/// The size a URL asks for: `w` and `h` whole pixels from kMinPictureSide to kMaxPictureSide;
/// one alone keeps `fallback`'s aspect ratio (the other side held within the limits); neither
/// gives `fallback`. Error naming `w` or `h` and the value for anything else.
Result<PictureSize> ParsePictureSize(std::string_view w, std::string_view h, PictureSize fallback);

/// How the server pictures a session's candidates: a posture through the render service (off
/// screen, kept in its cache), a routine through the showcase (planned, danced in Bullet,
/// rendered as an animated WebP, its playback report kept beside it). Service thread; what is
/// drawn elsewhere comes back through the completion queue.
class CandidatePictures {
 public:
  /// `renders` may be null (rendering is off: postures are not drawn, routines only danced).
  /// Posture pictures are `width` x `height` pixels, seen from `view` (front, side,
  /// three-quarter or top) unless a request names another.
  CandidatePictures(renders::RenderService* renders, RoutineShowcase& showcase,
                    CompletionQueue& completions, Metrics& metrics, int width, int height,
                    std::string view, MusicLibrary* music = nullptr)
      : renders_(renders),
        showcase_(showcase),
        completions_(completions),
        metrics_(metrics),
        width_(width),
        height_(height),
        view_(std::move(view)),
        music_(music) {}

  /// Whether postures are drawn at all.
  [[nodiscard]] bool drawing() const { return renders_ != nullptr; }
  /// The view a posture is seen from unless a request names another.
  [[nodiscard]] const std::string& default_view() const { return view_; }

  /// The default picture size (the server's `--image-size`).
  [[nodiscard]] PictureSize default_size() const { return {width_, height_}; }

  /// The postures a candidate's pictures are framed with, so that the candidate, the base
  /// posture and the learned parents shown beside it are at one scale: the candidate, the base
  /// posture and, when the candidate uses imagined elements, its learned parents.
  static std::vector<session::Genome> FramedWith(const LiveSession& session,
                                                 const session::Genome& candidate);
  /// Draws one posture of the session's space seen from `view` at `size` (from the cache when
  /// it was drawn before), framed to hold it and every posture of `frame`; the evolving limbs
  /// that differ from the base tinted when `highlight`; `done` runs on the service thread with
  /// the PNG. Precondition: drawing().
  void DrawPosture(const LiveSession& session, const session::Genome& genome, renders::View view,
                   PictureSize size, const std::vector<session::Genome>& frame, bool highlight,
                   double started, std::function<void(HttpReply)> done);
  /// The showcase's job for a routine session's candidate (one key per candidate, so that
  /// checking it and showing it share one dance); on music, its postures on the journaled
  /// beats and the song as its video's sound (none, said on stderr, when the song cannot be
  /// read now: the dance is the same). Error if its postures cannot be posed.
  Result<RoutineShowcase::Job> RoutineJob(const LiveSession& session, const std::string& candidate,
                                          const session::Genome& routine);
  /// A routine session's candidate, danced and rendered once and then kept: its video, or its
  /// playback report; `done` runs on the service thread.
  void DrawRoutine(const LiveSession& session, const std::string& candidate,
                   const session::Genome& routine, bool video, std::function<void(HttpReply)> done);
  /// Has the showcase dance and draw a routine (once, then kept): its video or its playback
  /// report; `done` runs on the service thread.
  void Show(RoutineShowcase::Job job, bool video, std::function<void(HttpReply)> done);
  /// Draws the current generation's candidates before anyone asks (postures in the default
  /// view), so that they are ready when evaluators ask; nothing when rendering is off.
  void Prerender(const LiveSession& session);

 private:
  renders::RenderService* renders_;
  RoutineShowcase& showcase_;
  CompletionQueue& completions_;
  Metrics& metrics_;
  int width_, height_;
  std::string view_;
  MusicLibrary* music_;
};

}  // namespace odori::service
