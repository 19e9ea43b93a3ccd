// The only file that sees tinyxml2: Choregraphe's XML files read into plain data.
#include "server/space/choregraphe_xml.h"

#include <tinyxml2.h>

#include <charconv>
#include <cstring>

namespace odori::space::choregraphe {
namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

// Choregraphe's elements carry a default namespace (two over the years); a prefixed copy would
// read alike, so names compare after any "prefix:".
std::string_view LocalName(const XMLElement& e) {
  std::string_view name = e.Name();
  if (auto colon = name.rfind(':'); colon != std::string_view::npos) name.remove_prefix(colon + 1);
  return name;
}

bool Is(const XMLElement& e, std::string_view local) { return LocalName(e) == local; }

std::string_view Trimmed(const char* text) {
  std::string_view s(text);
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\n'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\n'))
    s.remove_suffix(1);
  return s;
}

// Reads one element's attributes, each error naming the file, line, box and element.
class Attributes {
 public:
  // The names are kept by reference: the message is made only for an error.
  Attributes(const XMLElement& e, const std::string& source, const std::string& box)
      : e_(e), source_(source), box_(box) {}

  [[nodiscard]] bool Has(const char* name) const { return e_.Attribute(name) != nullptr; }
  [[nodiscard]] std::string Text(const char* name) const {
    const char* v = e_.Attribute(name);
    return v ? v : "";
  }
  Result<long long> Integer(const char* name, long long fallback) const {
    const char* v = e_.Attribute(name);
    if (!v) return fallback;
    const std::string_view s = Trimmed(v);
    long long out = 0;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size())
      return Fail(Where() + " " + name, "'" + std::string(v) + "' is not an integer");
    return out;
  }
  Result<double> Real(const char* name) const {
    const char* v = e_.Attribute(name);
    if (!v) return Fail(Where(), std::string("has no ") + name);
    const std::string_view s = Trimmed(v);
    double out = 0.0;
    // from_chars takes "nan" and "inf": the reader refuses them with a message that says so.
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size())
      return Fail(Where() + " " + name, "'" + std::string(v) + "' is not a number");
    return out;
  }
  Result<bool> Flag(const char* name, bool fallback) const {
    const char* v = e_.Attribute(name);
    if (!v) return fallback;
    const std::string_view s = Trimmed(v);
    if (s == "1" || s == "true") return true;
    if (s == "0" || s == "false") return false;
    return Fail(Where() + " " + name, "'" + std::string(v) + "' is not 0 or 1");
  }

 private:
  [[nodiscard]] std::string Where() const {
    return source_ + ":" + std::to_string(e_.GetLineNum()) +
           (box_.empty() ? "" : " (box '" + box_ + "')") + ", " + std::string(LocalName(e_));
  }

  const XMLElement& e_;
  const std::string& source_;
  const std::string& box_;
};

const std::string kRoot = "root";
const std::string kNoBox;

class XarReader {
 public:
  explicit XarReader(const std::string& source) : source_(source) {}

  // A box and everything inside it; `parent_path` names the boxes above it below the root
  // ("" for the root and its children), as demonstration names do.
  Result<XarBox> Box(const XMLElement& e, const std::string& parent_path, bool root) {
    XarBox box;
    box.line = e.GetLineNum();
    const char* name = e.Attribute("name");
    box.name = name ? name : "";
    ODORI_ASSIGN_OR_RETURN(id, Attributes(e, source_, parent_path).Integer("id", 0));
    box.id = id;
    // Named as demonstration names name it; a box without a name by its id.
    const std::string label = box.name.empty() ? "box " + std::to_string(box.id) : box.name;
    const std::string path = parent_path.empty() ? label : parent_path + "/" + label;
    const std::string inside = root ? "" : path;
    for (const XMLElement* c = e.FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (Is(*c, "Input") || Is(*c, "Output")) {
        const Attributes pa(*c, source_, path);
        XarPort port;
        port.name = pa.Text("name");
        ODORI_ASSIGN_OR_RETURN(port_id, pa.Integer("id", -1));
        ODORI_ASSIGN_OR_RETURN(nature, pa.Integer("nature", -1));
        port.id = port_id;
        port.nature = nature;
        (Is(*c, "Input") ? box.inputs : box.outputs).push_back(std::move(port));
      } else if (Is(*c, "Timeline")) {
        ODORI_ASSIGN_OR_RETURN(timeline, Timeline(*c, path, inside));
        box.timelines.push_back(std::move(timeline));
      } else if (Is(*c, "Diagram")) {
        ODORI_ASSIGN_OR_RETURN(diagram, Diagram(*c, inside));
        box.diagrams.push_back(std::move(diagram));
      }
    }
    return box;
  }

 private:
  // A box's timeline; `inside` is the path its nested boxes hang under.
  Result<XarTimeline> Timeline(const XMLElement& e, const std::string& path,
                               const std::string& inside) {
    XarTimeline t;
    t.line = e.GetLineNum();
    const Attributes a(e, source_, path);
    ODORI_ASSIGN_OR_RETURN(enabled, a.Flag("enable", false));
    ODORI_ASSIGN_OR_RETURN(fps, a.Integer("fps", 0));
    ODORI_ASSIGN_OR_RETURN(start, a.Integer("start_frame", 0));
    ODORI_ASSIGN_OR_RETURN(end, a.Integer("end_frame", -1));
    t.enabled = enabled;
    t.fps = fps;
    t.start_frame = start;
    t.end_frame = end;
    for (const XMLElement* c = e.FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (Is(*c, "ActuatorList")) {
        for (const XMLElement* curve = c->FirstChildElement(); curve;
             curve = curve->NextSiblingElement())
          if (Is(*curve, "ActuatorCurve")) {
            ODORI_ASSIGN_OR_RETURN(read, Curve(*curve, path));
            t.curves.push_back(std::move(read));
          }
      } else if (Is(*c, "BehaviorLayer")) {
        for (const XMLElement* k = c->FirstChildElement(); k; k = k->NextSiblingElement()) {
          if (!Is(*k, "BehaviorKeyframe")) continue;
          for (const XMLElement* d = k->FirstChildElement(); d; d = d->NextSiblingElement())
            if (Is(*d, "Diagram")) {
              ODORI_ASSIGN_OR_RETURN(diagram, Diagram(*d, inside));
              t.keyframe_diagrams.push_back(std::move(diagram));
            }
        }
      }
    }
    return t;
  }

  Result<XarCurve> Curve(const XMLElement& e, const std::string& path) {
    XarCurve curve;
    curve.line = e.GetLineNum();
    const Attributes a(e, source_, path);
    curve.actuator = a.Text("actuator");
    ODORI_ASSIGN_OR_RETURN(mute, a.Flag("mute", false));
    ODORI_ASSIGN_OR_RETURN(unit, a.Integer("unit", -1));
    curve.mute = mute;
    curve.unit = unit;
    for (const XMLElement* k = e.FirstChildElement(); k; k = k->NextSiblingElement()) {
      if (!Is(*k, "Key")) continue;
      XarKey key;
      key.line = k->GetLineNum();
      const Attributes ka(*k, source_, path);
      if (!ka.Has("frame"))
        return Fail(source_ + ":" + std::to_string(key.line) + " (box '" + path + "'), Key",
                    "has no frame");
      ODORI_ASSIGN_OR_RETURN(frame, ka.Integer("frame", 0));
      ODORI_ASSIGN_OR_RETURN(value, ka.Real("value"));
      key.frame = frame;
      key.value = value;
      for (const XMLElement* t = k->FirstChildElement(); t; t = t->NextSiblingElement()) {
        if (!Is(*t, "Tangent")) continue;
        const Attributes ta(*t, source_, path);
        XarTangent tangent;
        tangent.line = t->GetLineNum();
        tangent.interpolation = ta.Text("interpType");
        // Only a Bezier handle needs its parameters; the others may omit them.
        if (ta.Has("abscissaParam") || tangent.interpolation == "bezier") {
          ODORI_ASSIGN_OR_RETURN(x, ta.Real("abscissaParam"));
          tangent.abscissa = x;
        }
        if (ta.Has("ordinateParam") || tangent.interpolation == "bezier") {
          ODORI_ASSIGN_OR_RETURN(y, ta.Real("ordinateParam"));
          tangent.ordinate = y;
        }
        const std::string side = ta.Text("side");
        const std::string where =
            source_ + ":" + std::to_string(tangent.line) + " (box '" + path + "'), Tangent";
        if (side == "left") {
          if (key.left) return Fail(where, "a key has one left tangent at most");
          key.left = std::move(tangent);
        } else if (side == "right") {
          if (key.right) return Fail(where, "a key has one right tangent at most");
          key.right = std::move(tangent);
        } else {
          return Fail(where + " side", "'" + side + "' is not left or right");
        }
      }
      curve.keys.push_back(std::move(key));
    }
    return curve;
  }

  Result<XarDiagram> Diagram(const XMLElement& e, const std::string& path) {
    XarDiagram d;
    d.line = e.GetLineNum();
    for (const XMLElement* c = e.FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (Is(*c, "Box")) {
        ODORI_ASSIGN_OR_RETURN(box, Box(*c, path, false));
        d.boxes.push_back(std::move(box));
      } else if (Is(*c, "Link")) {
        const Attributes a(*c, source_, path.empty() ? kRoot : path);
        XarLink link;
        link.line = c->GetLineNum();
        ODORI_ASSIGN_OR_RETURN(output_owner, a.Integer("outputowner", -1));
        ODORI_ASSIGN_OR_RETURN(output, a.Integer("indexofoutput", -1));
        ODORI_ASSIGN_OR_RETURN(input_owner, a.Integer("inputowner", -1));
        ODORI_ASSIGN_OR_RETURN(input, a.Integer("indexofinput", -1));
        link.output_owner = output_owner;
        link.output = output;
        link.input_owner = input_owner;
        link.input = input;
        d.links.push_back(link);
      }
    }
    return d;
  }

  const std::string& source_;
};

// Parses the bytes; Error naming the line tinyxml2 stopped at.
Result<const XMLElement*> ParseDocument(XMLDocument* doc, std::string_view text,
                                        const std::string& source, std::string_view root) {
  if (doc->Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    std::string problem = doc->ErrorName();
    if (const char* detail = doc->ErrorStr()) problem = detail;
    return Fail(source + ":" + std::to_string(doc->ErrorLineNum()),
                "not well-formed XML (" + problem + ")");
  }
  const XMLElement* top = doc->RootElement();
  if (!top || !Is(*top, root))
    return Fail(source + ":" + std::to_string(top ? top->GetLineNum() : 1),
                "expected a " + std::string(root) + " element at the top" +
                    (top ? ", found " + std::string(top->Name()) : std::string()));
  return top;
}

}  // namespace

Result<XarBehavior> ParseXar(std::string_view text, const std::string& source) {
  XMLDocument doc;
  ODORI_ASSIGN_OR_RETURN(top, ParseDocument(&doc, text, source, "ChoregrapheProject"));
  const XMLElement* root = nullptr;
  for (const XMLElement* c = top->FirstChildElement(); c && !root; c = c->NextSiblingElement())
    if (Is(*c, "Box")) root = c;
  if (!root)
    return Fail(source + ":" + std::to_string(top->GetLineNum()),
                "ChoregrapheProject holds no root Box");
  XarReader reader(source);
  ODORI_ASSIGN_OR_RETURN(box, reader.Box(*root, "", true));
  return XarBehavior{std::move(box)};
}

Result<PmlProject> ParsePml(std::string_view text, const std::string& source) {
  XMLDocument doc;
  ODORI_ASSIGN_OR_RETURN(top, ParseDocument(&doc, text, source, "Package"));
  PmlProject project;
  if (const char* name = top->Attribute("name")) project.name = name;
  for (const XMLElement* c = top->FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (!Is(*c, "BehaviorDescriptions")) continue;
    for (const XMLElement* b = c->FirstChildElement(); b; b = b->NextSiblingElement()) {
      if (!Is(*b, "BehaviorDescription")) continue;
      const Attributes a(*b, source, kNoBox);
      project.behaviors.push_back({a.Text("name"), a.Text("src"), a.Text("xar"), b->GetLineNum()});
    }
  }
  return project;
}

}  // namespace odori::space::choregraphe
