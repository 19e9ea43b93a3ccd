#include "protocol/plain_score_frame.h"

#include <algorithm>
#include <cstddef>
#include <string>

#include "protocol/field_rules.h"

namespace odori::protocol {
namespace {

// Reads the plain shape only; every `return false` hands the frame to the general reader.
class PlainReader {
 public:
  explicit PlainReader(std::string_view text) : text_(text) {}

  void SkipSpace() {
    while (at_ < text_.size() && (text_[at_] == ' ' || text_[at_] == '\t' || text_[at_] == '\n' ||
                                  text_[at_] == '\r'))
      ++at_;
  }
  bool Take(char c) {
    SkipSpace();
    if (at_ >= text_.size() || text_[at_] != c) return false;
    ++at_;
    return true;
  }
  [[nodiscard]] bool AtEnd() {
    SkipSpace();
    return at_ == text_.size();
  }
  // A string of printable ASCII without escapes.
  bool String(std::string* out) {
    if (!Take('"')) return false;
    const std::size_t begin = at_;
    while (at_ < text_.size() && text_[at_] != '"') {
      const char c = text_[at_];
      if (c < 0x20 || c > 0x7e || c == '\\') return false;
      ++at_;
    }
    if (at_ >= text_.size()) return false;
    out->assign(text_.substr(begin, at_ - begin));
    ++at_;  // the closing quote
    return true;
  }
  // A JSON integer from 0 to kMaxScore written plainly (no sign, fraction or exponent).
  bool Score(int* out) {
    SkipSpace();
    const std::size_t begin = at_;
    while (at_ < text_.size() && text_[at_] >= '0' && text_[at_] <= '9' && at_ - begin < 4) ++at_;
    const std::size_t digits = at_ - begin;
    if (digits == 0 || digits > 3 || (digits > 1 && text_[begin] == '0')) return false;
    if (at_ < text_.size() && (text_[at_] == '.' || text_[at_] == 'e' || text_[at_] == 'E' ||
                               (text_[at_] >= '0' && text_[at_] <= '9')))
      return false;
    int v = 0;
    for (std::size_t i = begin; i < at_; ++i) v = 10 * v + (text_[i] - '0');
    if (v > kMaxScore) return false;
    *out = v;
    return true;
  }
  // {"criterion": n, ...}: 1 to kMaxCriteria distinct criteria of 1 to kMaxCriterionName
  // characters.
  bool Scores(std::vector<std::pair<std::string, int>>* out) {
    if (!Take('{')) return false;
    for (;;) {
      std::string name;
      int value = 0;
      if (!String(&name) || !Take(':') || !Score(&value)) return false;
      if (name.empty() || name.size() > kMaxCriterionName) return false;
      if (std::any_of(out->begin(), out->end(), [&](const auto& p) { return p.first == name; }))
        return false;
      out->emplace_back(std::move(name), value);
      if (out->size() > kMaxCriteria) return false;
      if (Take('}')) break;
      if (!Take(',')) return false;
    }
    // As the general reader gives them: in the order of a JSON object's keys.
    std::sort(out->begin(), out->end());
    return true;
  }

 private:
  std::string_view text_;
  std::size_t at_ = 0;
};

}  // namespace

std::optional<ScoreSubmit> ReadPlainScoreSubmit(std::string_view frame) {
  PlainReader in(frame);
  if (!in.Take('{')) return std::nullopt;
  ScoreSubmit m;
  std::string type;
  enum Field { kType, kId, kSession, kCandidate, kScoreId, kScores, kComment, kFields };
  bool seen[kFields] = {};
  for (;;) {
    std::string key;
    if (!in.String(&key) || !in.Take(':')) return std::nullopt;
    Field field;
    std::string* text = nullptr;
    if (key == "type") {
      field = kType, text = &type;
    } else if (key == "id") {
      field = kId, text = &m.id;
    } else if (key == "session") {
      field = kSession, text = &m.session;
    } else if (key == "candidate") {
      field = kCandidate, text = &m.candidate;
    } else if (key == "score_id") {
      field = kScoreId, text = &m.score_id;
    } else if (key == "comment") {
      field = kComment, text = &m.comment;
    } else if (key == "scores") {
      field = kScores;
    } else {
      return std::nullopt;
    }
    if (seen[field]) return std::nullopt;
    seen[field] = true;
    if (text ? !in.String(text) : !in.Scores(&m.scores)) return std::nullopt;
    if (in.Take('}')) break;
    if (!in.Take(',')) return std::nullopt;
  }
  if (!in.AtEnd()) return std::nullopt;
  for (int f = kType; f < kComment; ++f)
    if (!seen[f]) return std::nullopt;
  if (type != "score.submit" || !IsIdentifier(m.id) || !IsIdentifier(m.session) ||
      !IsIdentifier(m.candidate) || !IsIdentifier(m.score_id) || m.comment.size() > kMaxComment)
    return std::nullopt;
  return m;
}

}  // namespace odori::protocol
