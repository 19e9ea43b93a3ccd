#include "protocol/codec.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "common/check.h"
#include "protocol/field_rules.h"
#include "protocol/plain_score_frame.h"

namespace odori::protocol {
namespace {

using nlohmann::json;

// Thrown inside this file only, caught by ParseClientMessage.
struct Reject {
  ErrorCode code;
  std::string field;
  std::string message;
};

[[noreturn]] void Fail(const std::string& field, const std::string& message,
                       ErrorCode code = ErrorCode::kBadRequest) {
  throw Reject{code, field, message};
}

// A number as people write it (0.01, not 0.010000).
std::string Decimal(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

// The integer a JSON number is, if it is one. JSON and JSON Schema do not tell 7 from 7.0 (the
// schemas' "integer" accepts both), so neither does the server; 7.5 is no integer.
std::optional<std::int64_t> WholeNumber(const json& v) {
  if (v.is_number_integer() &&
      !(v.is_number_unsigned() &&
        v.get<std::uint64_t>() >
            static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())))
    return v.get<std::int64_t>();
  if (!v.is_number_float()) return std::nullopt;
  const double x = v.get<double>();
  // Within +-2^63 (exclusive above, where the double rounds up): converts exactly.
  if (!(x >= -9223372036854775808.0 && x < 9223372036854775808.0) || x != std::floor(x))
    return std::nullopt;
  return static_cast<std::int64_t>(x);
}

// Typed access to one JSON object's fields, remembering which were read so that the rest can
// be refused as unknown.
class Fields {
 public:
  Fields(const json& object, std::string prefix) : object_(object), prefix_(std::move(prefix)) {}

  [[nodiscard]] bool Has(const std::string& name) const { return object_.contains(name); }

  std::string String(const std::string& name, std::size_t min, std::size_t max,
                     bool optional = false) {
    const json* v = Get(name, optional);
    if (!v) return {};
    if (!v->is_string()) Fail(Path(name), "must be a string");
    const auto& s = v->get_ref<const std::string&>();
    if (s.size() < min || s.size() > max)
      Fail(Path(name),
           "must be " + std::to_string(min) + " to " + std::to_string(max) + " characters long");
    return s;
  }

  // An identifier: 1-64 characters of letters, digits and - _ . :
  std::string Id(const std::string& name) {
    std::string s = String(name, 1, kMaxIdLength);
    if (!IsIdentifier(s))
      Fail(Path(name), "may hold only letters, digits and - _ . :");
    return s;
  }

  bool Boolean(const std::string& name, bool fallback) {
    const json* v = Get(name, true);
    if (!v) return fallback;
    if (!v->is_boolean()) Fail(Path(name), "must be true or false");
    return v->get<bool>();
  }

  std::int64_t Integer(const std::string& name, std::int64_t min, std::int64_t max,
                       bool optional = false, std::int64_t fallback = 0) {
    const json* v = Get(name, optional);
    if (!v) return fallback;
    const std::optional<std::int64_t> whole = WholeNumber(*v);
    // Whole, but past 64 bits: out of range rather than no integer.
    const bool huge =
        !whole && (v->is_number_unsigned() ||
                   (v->is_number_float() && v->get<double>() == std::floor(v->get<double>())));
    if (!whole && !huge) Fail(Path(name), "must be an integer");
    if (!whole || *whole < min || *whole > max)
      Fail(Path(name), "must be from " + std::to_string(min) + " to " + std::to_string(max));
    return *whole;
  }

  double Number(const std::string& name, double min, double max, double fallback) {
    const json* v = Get(name, true);
    if (!v) return fallback;
    if (!v->is_number()) Fail(Path(name), "must be a number");
    const double x = v->get<double>();
    if (!(x >= min && x <= max))
      Fail(Path(name), "must be from " + Decimal(min) + " to " + Decimal(max));
    return x;
  }

  std::uint64_t Unsigned(const std::string& name) {
    const json* v = Get(name, false);
    if (v->is_number_unsigned()) return v->get<std::uint64_t>();
    if (v->is_number_float()) {
      // 2^64 and above do not fit; a double below it that is whole converts exactly.
      const double x = v->get<double>();
      if (x >= 0.0 && x < 18446744073709551616.0 && x == std::floor(x))
        return static_cast<std::uint64_t>(x);
    }
    const std::optional<std::int64_t> whole = WholeNumber(*v);
    if (!whole || *whole < 0) Fail(Path(name), "must be an integer from 0 to 18446744073709551615");
    return static_cast<std::uint64_t>(*whole);
  }

  const json& Array(const std::string& name, std::size_t min, std::size_t max,
                    bool optional = false) {
    static const json kEmpty = json::array();
    const json* v = Get(name, optional);
    if (!v) return kEmpty;
    if (!v->is_array()) Fail(Path(name), "must be an array");
    if (v->size() < min || v->size() > max)
      Fail(Path(name),
           "must have " + std::to_string(min) + " to " + std::to_string(max) + " items");
    return *v;
  }

  const json& Object(const std::string& name, bool optional = false) {
    static const json kNone = nullptr;
    const json* v = Get(name, optional);
    if (!v) return kNone;
    if (!v->is_object()) Fail(Path(name), "must be an object");
    return *v;
  }

  // Every field of the object must have been read.
  void NoOthers() const {
    for (const auto& [key, value] : object_.items())
      if (!read_.count(key)) Fail(Path(key), "is not a field of this message");
  }

  [[nodiscard]] std::string Path(const std::string& name) const {
    return prefix_.empty() ? name : prefix_ + "." + name;
  }

 private:
  const json* Get(const std::string& name, bool optional) {
    read_.insert(name);
    auto it = object_.find(name);
    if (it == object_.end()) {
      if (!optional) Fail(Path(name), "is missing");
      return nullptr;
    }
    return &*it;
  }

  const json& object_;
  std::string prefix_;
  std::set<std::string> read_;
};

ClientMessage ParseHello(Fields& f, std::string id) {
  Hello m;
  m.id = std::move(id);
  m.protocol = static_cast<int>(f.Integer("protocol", 0, 1000000));
  m.token = f.String("token", 1, 256);
  m.client = f.String("client", 0, 128, true);
  f.NoOthers();
  if (m.protocol != kProtocolVersion)
    Fail("protocol",
         "version " + std::to_string(m.protocol) + " is not supported; this server speaks " +
             std::to_string(kProtocolVersion),
         ErrorCode::kVersionUnsupported);
  return m;
}

ClientMessage ParseSessionCreate(Fields& f, std::string id) {
  SessionCreate m;
  m.id = std::move(id);
  m.space = f.String("space", 1, 128);
  std::set<std::string> seen;
  // A routine session composes whole postures: it has no limbs to evolve.
  const bool routines = f.Object("routines", true).is_object();
  const json& limbs = f.Array("limbs", 1, 32, routines);
  for (std::size_t i = 0; i < limbs.size(); ++i) {
    const std::string path = f.Path("limbs") + "[" + std::to_string(i) + "]";
    if (!limbs[i].is_string() || limbs[i].get_ref<const std::string&>().empty() ||
        limbs[i].get_ref<const std::string&>().size() > 64)
      Fail(path, "must be a limb name of 1 to 64 characters");
    if (!seen.insert(limbs[i].get<std::string>()).second) Fail(path, "is named twice");
    m.limbs.push_back(limbs[i].get<std::string>());
  }
  m.population = static_cast<int>(f.Integer("population", 2, 1000));
  m.generations = static_cast<int>(f.Integer("generations", 1, 1000));
  m.seed = f.Unsigned("seed");
  const json& criteria = f.Array("criteria", 1, 8, true);
  seen.clear();
  for (std::size_t i = 0; i < criteria.size(); ++i) {
    const std::string path = f.Path("criteria") + "[" + std::to_string(i) + "]";
    if (!criteria[i].is_object()) Fail(path, "must be an object");
    Fields c(criteria[i], path);
    Criterion cr;
    cr.name = c.String("name", 1, 64);
    cr.min = static_cast<int>(c.Integer("min", 0, 100, true, 1));
    cr.max = static_cast<int>(c.Integer("max", 0, 100, true, 10));
    cr.description = c.String("description", 0, kMaxCriterionDescription, true);
    c.NoOthers();
    if (cr.min >= cr.max) Fail(path, "min must be below max");
    if (!seen.insert(cr.name).second) Fail(path + ".name", "is named twice");
    m.criteria.push_back(cr);
  }
  m.panel = static_cast<int>(f.Integer("panel", 0, 100, true, 0));
  m.base = f.Integer("base", 1, std::numeric_limits<std::int64_t>::max(), true, 0);
  m.practice = static_cast<int>(f.Integer("practice", 0, 10, true, 0));
  m.balance_check = f.Boolean("balance_check", true);
  m.reference = f.Boolean("reference", false);
  m.repeats = static_cast<int>(f.Integer("repeats", 0, 5, true, 0));
  if (const json& machine = f.Object("machine", true); machine.is_object()) {
    Fields g(machine, f.Path("machine"));
    m.machine.enabled = g.Boolean("enabled", true);
    m.machine.threshold = g.Number("threshold", 0.01, 1.0, m.machine.threshold);
    m.machine.min_share = g.Number("min_share", 0.0, 1.0, m.machine.min_share);
    m.machine.pool = static_cast<int>(g.Integer("pool", 1, 50, true, m.machine.pool));
    m.machine.ahead = static_cast<int>(g.Integer("ahead", 0, 50, true, m.machine.ahead));
    if (g.Has("indistinct")) m.machine.indistinct = g.String("indistinct", 1, 32);
    if (m.machine.indistinct != "vary" && m.machine.indistinct != "vary_and_floor" &&
        m.machine.indistinct != "none")
      Fail(g.Path("indistinct"), "must be vary, vary_and_floor or none");
    m.machine.trust_items =
        static_cast<int>(g.Integer("trust_items", 0, 1000, true, m.machine.trust_items));
    if (g.Has("elite")) m.machine.elite = g.String("elite", 1, 32);
    if (m.machine.elite != "people" && m.machine.elite != "fittest")
      Fail(g.Path("elite"), "must be people or fittest");
    m.machine.screen = static_cast<int>(g.Integer("screen", 0, 50, true, m.machine.screen));
    if (g.Has("trust_on")) m.machine.trust_on = g.String("trust_on", 1, 32);
    if (m.machine.trust_on != "fitness" && m.machine.trust_on != "criteria")
      Fail(g.Path("trust_on"), "must be fitness or criteria");
    m.machine.vary_first = g.Boolean("vary_first", m.machine.vary_first);
    m.machine.full_when_trusted = g.Boolean("full_when_trusted", m.machine.full_when_trusted);
    g.NoOthers();
  }
  if (routines) {
    Fields g(f.Object("routines", true), f.Path("routines"));
    SessionCreate::Routines& r = m.routines;
    r.enabled = true;
    r.length = static_cast<int>(g.Integer("length", 2, 50, true, r.length));
    r.tau = g.Number("tau", 0.001, 100.0, r.tau);
    r.alpha = g.Number("alpha", 0.0001, 1.0, r.alpha);
    r.gamma = g.Number("gamma", 0.0, 1.0, r.gamma);
    r.step = g.Number("step", 0.2, 10.0, r.step);
    r.smoothness = g.Number("smoothness", 0.0, 10.0, r.smoothness);
    r.warmup = static_cast<int>(g.Integer("warmup", 0, 100000, true, r.warmup));
    r.check = g.Boolean("check", r.check);
    r.fall_penalty = g.Number("fall_penalty", 0.0, 10.0, r.fall_penalty);
    r.repeat_cost = g.Number("repeat_cost", 0.0, 100.0, r.repeat_cost);
    r.repeat_window = static_cast<int>(g.Integer("repeat_window", 1, 50, true, r.repeat_window));
    if (g.Has("music")) {
      r.music = g.String("music", 1, kMaxMusicName);
      if (!IsMusicFileName(r.music))
        Fail(g.Path("music"),
             "names a sound file of the server's music folder: letters, digits and - _ . "
             "(no folders), ending .wav, .mp3, .flac or .ogg");
    }
    g.NoOthers();
  }
  f.NoOthers();
  return m;
}

ClientMessage ParseSessionControl(Fields& f, std::string id) {
  SessionControl m;
  m.id = std::move(id);
  m.session = f.Id("session");
  const std::string action = f.String("action", 1, 16);
  if (action == "start") {
    m.action = SessionControl::Action::kStart;
  } else if (action == "pause") {
    m.action = SessionControl::Action::kPause;
  } else if (action == "resume") {
    m.action = SessionControl::Action::kResume;
  } else if (action == "close") {
    m.action = SessionControl::Action::kClose;
  } else {
    Fail("action", "must be start, pause, resume or close");
  }
  f.NoOthers();
  return m;
}

ClientMessage ParseScoreSubmit(Fields& f, std::string id) {
  ScoreSubmit m;
  m.id = std::move(id);
  m.session = f.Id("session");
  m.candidate = f.Id("candidate");
  m.score_id = f.Id("score_id");
  if (f.Has("revises")) m.revises = f.Id("revises");
  const json& scores = f.Object("scores");
  if (scores.empty() || scores.size() > kMaxCriteria)
    Fail(f.Path("scores"), "must have 1 to " + std::to_string(kMaxCriteria) + " criteria");
  for (const auto& [name, value] : scores.items()) {
    const std::string path = f.Path("scores") + "." + name;
    if (name.empty() || name.size() > kMaxCriterionName)
      Fail(path, "criterion names are 1 to " + std::to_string(kMaxCriterionName) + " characters");
    const std::optional<std::int64_t> score = WholeNumber(value);
    if (!score || *score < 0 || *score > kMaxScore)
      Fail(path, "must be an integer from 0 to " + std::to_string(kMaxScore));
    m.scores.emplace_back(name, static_cast<int>(*score));
  }
  m.comment = f.String("comment", 0, kMaxComment, true);
  f.NoOthers();
  return m;
}

ClientMessage Parse(const json& doc) {
  if (!doc.is_object()) Fail("", "a message is a JSON object");
  Fields f(doc, "");
  const std::string type = f.String("type", 1, 32);
  std::string id = f.Id("id");
  if (type == "hello") return ParseHello(f, std::move(id));
  if (type == "session.create") return ParseSessionCreate(f, std::move(id));
  if (type == "session.control") return ParseSessionControl(f, std::move(id));
  if (type == "session.get") {
    SessionGet m{std::move(id), f.Id("session")};
    f.NoOthers();
    return m;
  }
  if (type == "session.list") {
    f.NoOthers();
    return SessionList{std::move(id)};
  }
  if (type == "space.list") {
    f.NoOthers();
    return SpaceList{std::move(id)};
  }
  if (type == "invite.create") {
    InviteCreate m{std::move(id), f.Id("session"), f.String("name", 1, 128)};
    f.NoOthers();
    return m;
  }
  if (type == "invite.revoke") {
    InviteRevoke m{std::move(id), f.Id("session"), f.Id("invite")};
    f.NoOthers();
    return m;
  }
  if (type == "score.submit") return ParseScoreSubmit(f, std::move(id));
  if (type == "events.resume") {
    EventsResume m;
    m.id = std::move(id);
    m.session = f.Id("session");
    m.after_seq = f.Integer("after_seq", 0, std::numeric_limits<std::int64_t>::max());
    f.NoOthers();
    return m;
  }
  Fail("type",
       "'" + type + "' is not a message type of protocol " + std::to_string(kProtocolVersion));
}

// Server-built object text, spliced into a frame as it is ("{}" when empty).
std::string_view ObjectText(const std::string& text) {
  if (text.empty()) return "{}";
  ODORI_CHECK_MSG(text.front() == '{' && text.back() == '}',
                  "server-built JSON is not an object: " + text);
  return text;
}

}  // namespace

std::string_view ErrorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::kBadRequest:
      return "bad_request";
    case ErrorCode::kUnauthorized:
      return "unauthorized";
    case ErrorCode::kForbidden:
      return "forbidden";
    case ErrorCode::kNotFound:
      return "not_found";
    case ErrorCode::kConflict:
      return "conflict";
    case ErrorCode::kRateLimited:
      return "rate_limited";
    case ErrorCode::kTooLarge:
      return "too_large";
    case ErrorCode::kVersionUnsupported:
      return "version_unsupported";
    case ErrorCode::kGenerationClosed:
      return "generation_closed";
    case ErrorCode::kInternal:
      return "internal";
  }
  return "internal";
}

std::string_view TypeName(const ClientMessage& message) {
  struct Names {
    std::string_view operator()(const Hello&) const { return "hello"; }
    std::string_view operator()(const SessionCreate&) const { return "session.create"; }
    std::string_view operator()(const SessionControl&) const { return "session.control"; }
    std::string_view operator()(const SessionGet&) const { return "session.get"; }
    std::string_view operator()(const SessionList&) const { return "session.list"; }
    std::string_view operator()(const SpaceList&) const { return "space.list"; }
    std::string_view operator()(const InviteCreate&) const { return "invite.create"; }
    std::string_view operator()(const InviteRevoke&) const { return "invite.revoke"; }
    std::string_view operator()(const ScoreSubmit&) const { return "score.submit"; }
    std::string_view operator()(const EventsResume&) const { return "events.resume"; }
  };
  return std::visit(Names{}, message);
}

const std::string& RequestId(const ClientMessage& message) {
  return std::visit([](const auto& m) -> const std::string& { return m.id; }, message);
}

std::variant<ClientMessage, Rejection> ParseClientMessage(std::string_view frame,
                                                          const Limits& limits) {
  if (frame.size() <= limits.max_frame_bytes)
    if (auto plain = ReadPlainScoreSubmit(frame)) return ClientMessage{std::move(*plain)};
  return ParseClientMessageThroughTree(frame, limits);
}

std::variant<ClientMessage, Rejection> ParseClientMessageThroughTree(std::string_view frame,
                                                                     const Limits& limits) {
  if (frame.size() > limits.max_frame_bytes)
    return Rejection{ErrorCode::kTooLarge,
                     "a frame is at most " + std::to_string(limits.max_frame_bytes) + " bytes, " +
                         "this one has " + std::to_string(frame.size()),
                     "", ""};
  const json doc = json::parse(frame, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return Rejection{ErrorCode::kBadRequest, "the frame is not JSON", "", ""};
  try {
    return Parse(doc);
  } catch (const Reject& r) {
    Rejection out{r.code, r.field.empty() ? r.message : r.field + ": " + r.message, r.field, ""};
    // Name the request the error answers when its id could be read.
    if (doc.is_object()) {
      auto it = doc.find("id");
      if (it != doc.end() && it->is_string() && IsIdentifier(it->get_ref<const std::string&>()))
        out.id = it->get_ref<const std::string&>();
    }
    return out;
  } catch (const json::exception& e) {
    return Rejection{ErrorCode::kBadRequest, std::string("malformed message: ") + e.what(), "", ""};
  }
}

ErrorReply ToErrorReply(const Rejection& rejection) {
  return {rejection.id, rejection.code, rejection.message, rejection.field};
}

std::string Serialize(const Welcome& m) {
  json j = {{"type", "welcome"},
            {"id", m.id},
            {"protocol", kProtocolVersion},
            {"role", m.role},
            {"server", m.server},
            {"limits",
             {{"max_frame_bytes", m.limits.max_frame_bytes},
              {"max_messages_per_second", m.limits.max_messages_per_second},
              {"idle_timeout_s", m.limits.idle_timeout_s},
              {"max_queued_messages", m.limits.max_queued_messages}}}};
  if (!m.session.empty()) j["session"] = m.session;
  if (!m.evaluator.empty()) j["evaluator"] = m.evaluator;
  return j.dump();
}

// The server's own JSON texts (result and event data) are spliced in as they are: parsing them
// again to write them out would double the cost of every reply on the hot path.
std::string Serialize(const Result& m) {
  std::string out = "{\"type\":\"result\",\"id\":";
  out += json(m.id).dump();
  out += ",\"result\":";
  out += ObjectText(m.result_json);
  out += '}';
  return out;
}

std::string Serialize(const ErrorReply& m) {
  json j = {{"type", "error"},
            {"id", m.id.empty() ? json(nullptr) : json(m.id)},
            {"code", std::string(ErrorCodeName(m.code))},
            {"message", m.message}};
  if (!m.field.empty()) j["field"] = m.field;
  return j.dump();
}

std::string Serialize(const Event& m) {
  std::string out = "{\"type\":\"event\",\"session\":";
  out += json(m.session).dump();
  out += ",\"seq\":";
  out += std::to_string(m.seq);
  out += ",\"name\":";
  out += json(m.name).dump();
  out += ",\"data\":";
  out += ObjectText(m.data_json);
  out += '}';
  return out;
}

std::string Serialize(const ClientMessage& message) {
  json j = {{"type", std::string(TypeName(message))}, {"id", RequestId(message)}};
  struct Fill {
    json& j;
    void operator()(const Hello& m) const {
      j["protocol"] = m.protocol;
      j["token"] = m.token;
      if (!m.client.empty()) j["client"] = m.client;
    }
    void operator()(const SessionCreate& m) const {
      j["space"] = m.space;
      if (!m.limbs.empty()) j["limbs"] = m.limbs;  // a routine session has none
      j["population"] = m.population;
      j["generations"] = m.generations;
      j["seed"] = m.seed;
      if (!m.criteria.empty()) {
        j["criteria"] = json::array();
        for (const Criterion& c : m.criteria) {
          j["criteria"].push_back({{"name", c.name}, {"min", c.min}, {"max", c.max}});
          if (!c.description.empty()) j["criteria"].back()["description"] = c.description;
        }
      }
      if (m.panel) j["panel"] = m.panel;
      if (m.base) j["base"] = m.base;
      if (m.practice) j["practice"] = m.practice;
      if (!m.balance_check) j["balance_check"] = false;
      if (m.reference) j["reference"] = true;
      if (m.repeats) j["repeats"] = m.repeats;
      if (m.machine.enabled)
        j["machine"] = {{"threshold", m.machine.threshold},
                        {"min_share", m.machine.min_share},
                        {"pool", m.machine.pool},
                        {"ahead", m.machine.ahead},
                        {"indistinct", m.machine.indistinct},
                        {"trust_items", m.machine.trust_items},
                        {"elite", m.machine.elite},
                        {"screen", m.machine.screen},
                        {"trust_on", m.machine.trust_on},
                        {"vary_first", m.machine.vary_first},
                        {"full_when_trusted", m.machine.full_when_trusted}};
      if (m.routines.enabled)
        j["routines"] = {{"length", m.routines.length},
                         {"tau", m.routines.tau},
                         {"alpha", m.routines.alpha},
                         {"gamma", m.routines.gamma},
                         {"step", m.routines.step},
                         {"smoothness", m.routines.smoothness},
                         {"warmup", m.routines.warmup},
                         {"check", m.routines.check},
                         {"fall_penalty", m.routines.fall_penalty},
                         {"repeat_cost", m.routines.repeat_cost},
                         {"repeat_window", m.routines.repeat_window}};
      if (m.routines.enabled && !m.routines.music.empty())
        j["routines"]["music"] = m.routines.music;
    }
    void operator()(const SessionControl& m) const {
      static const char* kNames[] = {"start", "pause", "resume", "close"};
      j["session"] = m.session;
      j["action"] = kNames[static_cast<int>(m.action)];
    }
    void operator()(const SessionGet& m) const { j["session"] = m.session; }
    void operator()(const SessionList&) const {}
    void operator()(const SpaceList&) const {}
    void operator()(const InviteCreate& m) const {
      j["session"] = m.session;
      j["name"] = m.name;
    }
    void operator()(const InviteRevoke& m) const {
      j["session"] = m.session;
      j["invite"] = m.invite;
    }
    void operator()(const ScoreSubmit& m) const {
      j["session"] = m.session;
      j["candidate"] = m.candidate;
      j["score_id"] = m.score_id;
      if (!m.revises.empty()) j["revises"] = m.revises;
      j["scores"] = json::object();
      for (const auto& [name, value] : m.scores) j["scores"][name] = value;
      if (!m.comment.empty()) j["comment"] = m.comment;
    }
    void operator()(const EventsResume& m) const {
      j["session"] = m.session;
      j["after_seq"] = m.after_seq;
    }
  };
  std::visit(Fill{j}, message);
  return j.dump();
}

}  // namespace odori::protocol
