#include "server/observe/bvh.h"

#include <charconv>
#include <cmath>
#include <numbers>
#include <optional>

#include "common/file_io.h"

namespace odori::observe {
namespace {

struct Token {
  std::string_view text;
  int line = 0;
};

// Whitespace-separated tokens with their line numbers; '{' and '}' always stand alone.
std::vector<Token> Tokenize(std::string_view text) {
  std::vector<Token> out;
  int line = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
    } else if (c == '{' || c == '}') {
      out.push_back({text.substr(i, 1), line});
      ++i;
    } else {
      const std::size_t start = i;
      while (i < text.size() && text[i] != ' ' && text[i] != '\t' && text[i] != '\r' &&
             text[i] != '\n' && text[i] != '{' && text[i] != '}')
        ++i;
      out.push_back({text.substr(start, i - start), line});
    }
  }
  return out;
}

class Parser {
 public:
  Parser(std::vector<Token> tokens, std::string source)
      : tokens_(std::move(tokens)), source_(std::move(source)) {}

  Result<BvhMotion> Parse() {
    BvhMotion m;
    if (!Accept("HIERARCHY")) return Fail(Line(), "expected HIERARCHY at the start");
    if (!Accept("ROOT")) return Fail(Line(), "expected ROOT after HIERARCHY");
    int channels = 0;
    ODORI_TRY(Joint(&m, -1, &channels));
    if (At() != "MOTION") return Fail(Line(), "expected MOTION after the hierarchy");
    ++pos_;
    if (!Accept("Frames:")) return Fail(Line(), "expected 'Frames:'");
    ODORI_ASSIGN_OR_RETURN(frames, Number("the frame count"));
    if (frames < 1 || frames != std::floor(frames) || frames > 10'000'000)
      return Fail(LineOfPrevious(), "the frame count must be a positive whole number");
    if (!Accept("Frame") || !Accept("Time:")) return Fail(Line(), "expected 'Frame Time:'");
    ODORI_ASSIGN_OR_RETURN(frame_time, Number("the frame time"));
    if (!(frame_time > 0) || frame_time > 10)
      return Fail(LineOfPrevious(), "the frame time must be a positive number of seconds");
    m.frame_time = frame_time;
    const auto rows = static_cast<Eigen::Index>(frames);
    m.frames.resize(rows, channels);
    for (Eigen::Index r = 0; r < rows && channels > 0; ++r) {
      if (pos_ >= tokens_.size())
        return Fail(LineOfPrevious(), "the file announces " + std::to_string(rows) +
                                          " frames but has " + std::to_string(r));
      const int line = tokens_[pos_].line;
      for (int c = 0; c < channels; ++c) {
        if (pos_ >= tokens_.size() || tokens_[pos_].line != line)
          return Fail(line, "frame " + std::to_string(r + 1) + " has " + std::to_string(c) +
                                " values, the skeleton " + std::to_string(channels) + " channels");
        ODORI_ASSIGN_OR_RETURN(v, Number("value " + std::to_string(c + 1)));
        m.frames(r, c) = v;
      }
      if (pos_ < tokens_.size() && tokens_[pos_].line == line)
        return Fail(line, "frame " + std::to_string(r + 1) + " has more than " +
                              std::to_string(channels) + " values");
    }
    if (pos_ < tokens_.size())
      return Fail(Line(), "more frames than the " + std::to_string(rows) + " announced");
    return m;
  }

 private:
  // JOINT/ROOT body after the keyword: name { OFFSET x y z CHANNELS n ... children }
  Result<void> Joint(BvhMotion* m, int parent, int* channels) {
    if (pos_ >= tokens_.size()) return Fail(Line(), "expected a joint name");
    BvhJoint j;
    // The name is the rest of the line: 3ds Max writes Biped names with spaces in them.
    const int line = tokens_[pos_].line;
    j.name = std::string(tokens_[pos_++].text);
    while (pos_ < tokens_.size() && tokens_[pos_].line == line && tokens_[pos_].text != "{")
      j.name += " " + std::string(tokens_[pos_++].text);
    j.parent = parent;
    if (!Accept("{")) return Fail(Line(), "expected '{' after joint " + j.name);
    ODORI_TRY(Offset(&j));
    if (!Accept("CHANNELS")) return Fail(Line(), "expected CHANNELS in joint " + j.name);
    ODORI_ASSIGN_OR_RETURN(count, Number("the channel count"));
    if (count < 0 || count > 6 || count != std::floor(count))
      return Fail(LineOfPrevious(), "joint " + j.name + ": a joint has 0 to 6 channels");
    for (int c = 0; c < static_cast<int>(count); ++c) {
      const std::string_view name = At();
      const Channel* channel = nullptr;
      static const std::pair<std::string_view, Channel> kNames[] = {
          {"Xposition", Channel::kXposition}, {"Yposition", Channel::kYposition},
          {"Zposition", Channel::kZposition}, {"Xrotation", Channel::kXrotation},
          {"Yrotation", Channel::kYrotation}, {"Zrotation", Channel::kZrotation}};
      for (const auto& [n, ch] : kNames)
        if (name == n) channel = &ch;
      if (!channel)
        return Fail(Line(), "joint " + j.name + ": '" + std::string(name) +
                                "' is not a channel (it announced " + std::to_string(int(count)) +
                                " channels)");
      j.channels.push_back(*channel);
      ++pos_;
    }
    j.first_channel = *channels;
    *channels += static_cast<int>(j.channels.size());
    const int index = static_cast<int>(m->joints.size());
    m->joints.push_back(j);
    while (true) {
      if (Accept("}")) return {};
      if (Accept("JOINT")) {
        ODORI_TRY(Joint(m, index, channels));
      } else if (At() == "End" && pos_ + 1 < tokens_.size() && tokens_[pos_ + 1].text == "Site") {
        pos_ += 2;
        BvhJoint end;
        end.name = m->joints[static_cast<std::size_t>(index)].name + "_end";
        end.parent = index;
        end.end_site = true;
        end.first_channel = *channels;
        if (!Accept("{")) return Fail(Line(), "expected '{' after End Site");
        ODORI_TRY(Offset(&end));
        if (!Accept("}")) return Fail(Line(), "expected '}' closing End Site");
        m->joints.push_back(end);
      } else {
        return Fail(Line(), pos_ >= tokens_.size()
                                ? "the hierarchy ends without closing joint " + j.name
                                : "unexpected '" + std::string(At()) + "' in joint " + j.name);
      }
    }
  }

  Result<void> Offset(BvhJoint* j) {
    if (!Accept("OFFSET")) return Fail(Line(), "expected OFFSET in joint " + j->name);
    for (int a = 0; a < 3; ++a) {
      ODORI_ASSIGN_OR_RETURN(v, Number("offset of joint " + j->name));
      j->offset[a] = v;
    }
    return {};
  }

  Result<double> Number(const std::string& what) {
    if (pos_ >= tokens_.size())
      return Fail(LineOfPrevious(), "expected " + what + ", the file ends");
    const Token t = tokens_[pos_];
    double v = 0;
    const auto [end, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
    if (ec != std::errc() || end != t.text.data() + t.text.size() || !std::isfinite(v))
      return Fail(t.line, what + ": '" + std::string(t.text) + "' is not a number");
    ++pos_;
    return v;
  }

  bool Accept(std::string_view word) {
    if (At() != word) return false;
    ++pos_;
    return true;
  }
  [[nodiscard]] std::string_view At() const {
    return pos_ < tokens_.size() ? tokens_[pos_].text : "";
  }
  [[nodiscard]] int Line() const {
    return pos_ < tokens_.size() ? tokens_[pos_].line : LineOfPrevious();
  }
  [[nodiscard]] int LineOfPrevious() const {
    return pos_ > 0 && !tokens_.empty() ? tokens_[std::min(pos_, tokens_.size()) - 1].line : 1;
  }
  [[nodiscard]] Error Fail(int line, const std::string& message) const {
    return Error{source_ + ":" + std::to_string(line), message};
  }

  std::vector<Token> tokens_;
  std::string source_;
  std::size_t pos_ = 0;
};

}  // namespace

int BvhMotion::Find(std::string_view name) const {
  for (std::size_t j = 0; j < joints.size(); ++j)
    if (joints[j].name == name) return static_cast<int>(j);
  return -1;
}

Result<BvhMotion> ParseBvh(std::string_view text, std::string_view source) {
  return Parser(Tokenize(text), std::string(source)).Parse();
}

Result<BvhMotion> LoadBvh(const std::filesystem::path& path) {
  ODORI_ASSIGN_OR_RETURN(text, ReadTextFile(path, "motion capture"));
  return ParseBvh(text, path.string());
}

namespace {

// World poses for one row of channel values (none: every channel 0, the rest pose).
std::vector<Eigen::Isometry3d> PosesFor(const BvhMotion& motion,
                                        const std::optional<Eigen::Index>& frame) {
  std::vector<Eigen::Isometry3d> poses(motion.joints.size(), Eigen::Isometry3d::Identity());
  for (std::size_t j = 0; j < motion.joints.size(); ++j) {
    const BvhJoint& joint = motion.joints[j];
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    local.translation() = joint.offset;
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      const double v =
          frame ? motion.frames(*frame, joint.first_channel + static_cast<int>(c)) : 0.0;
      const double rad = v * std::numbers::pi / 180.0;
      switch (joint.channels[c]) {
        case Channel::kXposition:
          local.translation().x() += v;
          break;
        case Channel::kYposition:
          local.translation().y() += v;
          break;
        case Channel::kZposition:
          local.translation().z() += v;
          break;
        case Channel::kXrotation:
          local.rotate(Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitX()));
          break;
        case Channel::kYrotation:
          local.rotate(Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitY()));
          break;
        case Channel::kZrotation:
          local.rotate(Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ()));
          break;
      }
    }
    poses[j] = joint.parent < 0 ? local : poses[static_cast<std::size_t>(joint.parent)] * local;
  }
  return poses;
}

}  // namespace

std::vector<Eigen::Isometry3d> JointPoses(const BvhMotion& motion, Eigen::Index frame) {
  return PosesFor(motion, frame);
}

std::vector<Eigen::Isometry3d> RestPoses(const BvhMotion& motion) {
  return PosesFor(motion, std::nullopt);
}

}  // namespace odori::observe
