#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace odori::protocol {

/// The protocol version this build speaks (docs/PROTOCOL.md).
inline constexpr int kProtocolVersion = 1;

/// Stable error codes; their names are part of the protocol.
enum class ErrorCode {
  kBadRequest,
  kUnauthorized,
  kForbidden,
  kNotFound,
  kConflict,
  kRateLimited,
  kTooLarge,
  kVersionUnsupported,
  kGenerationClosed,
  kInternal,
};

/// "bad_request", "unauthorized", ...
std::string_view ErrorCodeName(ErrorCode code);

// Client to server. Every message carries the request id its reply will repeat.

/// Opens a connection: the version the client speaks and its token (operator or invitation).
struct Hello {
  std::string id;
  int protocol = 0;
  std::string token;
  std::string client;  ///< free text naming the client, may be empty
};

/// One scoring criterion: integer scores from min to max.
struct Criterion {
  std::string name;
  int min = 1;
  int max = 10;
  /// What the criterion means, as evaluators are shown it (empty: none; the paper's two have
  /// defaults).
  std::string description{};
};

/// Operator: a new evolutionary session on a dance space.
struct SessionCreate {
  std::string id;
  std::string space;
  std::vector<std::string> limbs;  ///< limbs that evolve (the others keep learned elements)
  int population = 0;
  int generations = 0;
  std::uint64_t seed = 0;
  /// Empty: the paper's two, "basic feature retention" and "innovation", 1-10, with their
  /// descriptions.
  std::vector<Criterion> criteria;
  int panel = 0;  ///< evaluators a generation waits for (0: whoever has joined)
  /// The posture evolution starts from (0: the space's first learned posture).
  std::int64_t base = 0;
  /// Learned postures an evaluator may score for practice before the real items (not counted).
  int practice = 0;
  /// Candidates that cannot stand (even with the legs compensated) are never shown.
  bool balance_check = true;
  /// Hidden among each evaluator's candidates: the base posture, and repeats of candidates it
  /// scored before, to check its scoring; those scores never count towards fitness.
  bool reference = false;
  int repeats = 0;
  /// Semi-interactive evolution: a machine evaluator learns the panel's scores and, once its
  /// agreement with the panel reaches `threshold`, scores all but `min_share` (at least) of
  /// each generation alone.
  struct Machine {
    bool enabled = false;
    double threshold = 0.6;
    double min_share = 0.2;
    /// Each generation is the most promising of this many times as many bred genomes, by the
    /// machine's prediction and uncertainty (1: evolution's own).
    int pool = 4;
    /// Generations bred on the machine's estimates alone before each one people see.
    int ahead = 8;
    /// After a panel that could not tell the candidates apart: "vary" (the next generation
    /// smaller and more varied), "vary_and_floor" (and trust needs the indistinct level too)
    /// or "none".
    std::string indistinct = "vary";
    /// Trust is judged on the newest generations' held-out candidates holding this many
    /// together (0: the last six generations).
    int trust_items = 30;
    /// The elite of a generation bred ahead: "people" (people's best in the session) or
    /// "fittest" (the fittest of the generation just scored).
    std::string elite = "people";
    /// A varied generation's far children: the machine's highest bounds of this many times as
    /// many (0: as bred).
    int screen = 16;
    /// What trust is judged on: "fitness" (the mean over criteria evolution selects by) or
    /// "criteria" (every criterion alone).
    std::string trust_on = "fitness";
    /// With indistinct vary or vary_and_floor: the first bred generation is varied as well.
    bool vary_first = true;
    /// With indistinct vary or vary_and_floor: a varied generation the machine is trusted
    /// with is as large as any (people audit the same few of it).
    bool full_when_trusted = true;
  };
  Machine machine{};
  /// A routine session: candidates are routines of the space's scored postures from `base`,
  /// composed by Softmax (temperature `tau`) over Sarsa values (`alpha`, `gamma`) learned first
  /// from the postures' scores (`warmup` episodes) and then from the panel's; `limbs` is then
  /// not needed.
  struct Routines {
    bool enabled = false;
    int length = 6;
    double tau = 0.3;
    double alpha = 0.3;
    double gamma = 0.9;
    double step = 1.0;
    double smoothness = 0.5;
    int warmup = 200;
    bool check = true;  ///< each routine danced in physics first; one that falls is not shown
    double fall_penalty = 1.0;
    /// Taken off a posture's value when the routine danced it within its last
    /// `repeat_window` postures, so that routines do not rock between two postures.
    double repeat_cost = 1.0;
    int repeat_window = 4;
    /// A sound file of the server's music folder (IsMusicFileName): the routines go on its
    /// tracked beats and evaluators watch them with it as sound. Empty: no music.
    std::string music{};
  };
  Routines routines{};
};

/// Operator: drive a session.
struct SessionControl {
  enum class Action { kStart, kPause, kResume, kClose };
  std::string id;
  std::string session;
  Action action = Action::kStart;
};

/// Operator or the session's evaluator: the session's state.
struct SessionGet {
  std::string id;
  std::string session;
};

/// Operator: every session.
struct SessionList {
  std::string id;
};

/// Operator: every dance space a session can be created on.
struct SpaceList {
  std::string id;
};

/// Operator: an invitation token for one evaluator of one session.
struct InviteCreate {
  std::string id;
  std::string session;
  std::string name;  ///< how the operator knows the evaluator
};

/// Operator: an invitation no longer admits anyone.
struct InviteRevoke {
  std::string id;
  std::string session;
  std::string invite;
};

/// Evaluator: scores for one candidate it was given. `score_id` is the client's own id for the
/// score: sending it again is harmless. With `revises`, the score is a new version of the
/// evaluator's own earlier score of the same candidate in the generation under way, which it
/// replaces in everything that counts.
struct ScoreSubmit {
  std::string id;
  std::string session;
  std::string candidate;
  std::string score_id;
  std::string revises;  ///< the score_id this score revises; empty for a first score
  std::vector<std::pair<std::string, int>> scores;  ///< criterion name -> score
  std::string comment;
};

/// Events of a session after `after_seq` (a reconnecting client names the last it saw).
struct EventsResume {
  std::string id;
  std::string session;
  std::int64_t after_seq = 0;
};

using ClientMessage =
    std::variant<Hello, SessionCreate, SessionControl, SessionGet, SessionList, SpaceList,
                 InviteCreate, InviteRevoke, ScoreSubmit, EventsResume>;

/// The wire name of a client message ("hello", "session.create", ...).
std::string_view TypeName(const ClientMessage& message);
/// The request id every client message carries.
const std::string& RequestId(const ClientMessage& message);

/// Why a frame was refused: the code, a message naming the offending field, the field's path
/// ("scores.innovation"), and the request id when it could be read.
struct Rejection {
  ErrorCode code = ErrorCode::kBadRequest;
  std::string message;
  std::string field;
  std::string id;
};

// Server to client.

/// Limits the server enforces on a connection, told to the client in `welcome`.
struct Limits {
  std::size_t max_frame_bytes = 64 * 1024;
  int max_messages_per_second = 50;
  int idle_timeout_s = 60;
  int max_queued_messages = 256;
};

/// The reply to `hello`.
struct Welcome {
  std::string id;
  std::string role;  ///< "operator" or "evaluator"
  std::string server;
  std::string session;    ///< an evaluator's session; empty for operators
  std::string evaluator;  ///< an evaluator's own id (as events name it); empty for operators
  Limits limits;
};

/// A successful reply: `result` is a JSON object (text) built by the server.
struct Result {
  std::string id;
  std::string result_json = "{}";
};

/// A failed request (or a frame that could not be read: `id` empty).
struct ErrorReply {
  std::string id;
  ErrorCode code = ErrorCode::kInternal;
  std::string message;
  std::string field;
};

/// A session event: per-session monotonic `seq`, a name and its data (a JSON object, text).
struct Event {
  std::string session;
  std::int64_t seq = 0;
  std::string name;
  std::string data_json = "{}";
};

}  // namespace odori::protocol
