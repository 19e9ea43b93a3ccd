#pragma once
// JSON text written straight into a string, for the few messages made once per score: building
// an nlohmann::json tree (a std::map per object) to print it was a tenth of the server's work
// per score. Given its keys in ascending order, an object comes out byte for byte as
// nlohmann's dump() prints the same tree, so journals and events read the same either way.

#include <cassert>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace odori {

class JsonWriter {
 public:
  JsonWriter& BeginObject() { return Open('{'); }
  JsonWriter& EndObject() { return Close('}'); }
  JsonWriter& BeginArray() { return Open('['); }
  JsonWriter& EndArray() { return Close(']'); }

  /// The next member's key; keys of one object must come in ascending byte order.
  JsonWriter& Key(std::string_view key) {
    assert(!first_.empty());
    Separate();
    AppendString(key);
    out_ += ':';
    after_key_ = true;
    return *this;
  }
  JsonWriter& String(std::string_view value) {
    Separate();
    AppendString(value);
    return *this;
  }
  JsonWriter& Int(std::int64_t value) {
    Separate();
    out_ += std::to_string(value);
    return *this;
  }
  JsonWriter& Bool(bool value) {
    Separate();
    out_ += value ? "true" : "false";
    return *this;
  }

  /// The text; the writer is empty afterwards.
  std::string Take() {
    assert(first_.empty());
    return std::exchange(out_, {});
  }

 private:
  JsonWriter& Open(char c) {
    Separate();
    out_ += c;
    first_.push_back(true);
    return *this;
  }
  JsonWriter& Close(char c) {
    assert(!first_.empty());
    first_.pop_back();
    out_ += c;
    return *this;
  }
  // A comma before every value but the first of its object or array; none after a key.
  void Separate() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (first_.empty()) return;
    if (!first_.back()) out_ += ',';
    first_.back() = false;
  }
  // nlohmann's escaping with ensure_ascii off: the two-character escapes, \u00xx for the other
  // control characters, every other byte as it is (the text came from parsed, valid UTF-8).
  void AppendString(std::string_view s) {
    out_ += '"';
    for (const char ch : s) {
      switch (ch) {
        case '"':
          out_ += "\\\"";
          break;
        case '\\':
          out_ += "\\\\";
          break;
        case '\b':
          out_ += "\\b";
          break;
        case '\f':
          out_ += "\\f";
          break;
        case '\n':
          out_ += "\\n";
          break;
        case '\r':
          out_ += "\\r";
          break;
        case '\t':
          out_ += "\\t";
          break;
        default:
          if (static_cast<unsigned char>(ch) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(ch));
            out_ += buf;
          } else {
            out_ += ch;
          }
      }
    }
    out_ += '"';
  }

  std::string out_;
  std::vector<bool> first_;
  bool after_key_ = false;
};

}  // namespace odori
