#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"

/// Choregraphe's files as plain data: what `choregraphe_xml.cc` (the only tinyxml2 user) reads
/// out of a behavior (`.xar`) and a project (`.pml`), element by element with its line, before
/// any meaning is given to it (see choregraphe_behavior.h). Elements are matched by local name,
/// so both of Choregraphe's namespaces read alike; unknown elements and attributes are ignored.
namespace odori::space::choregraphe {

/// A Key's handle on one side: `Tangent side= interpType= abscissaParam= ordinateParam=`.
struct XarTangent {
  std::string interpolation;  ///< "bezier", "linear" or "constant" as written
  double abscissa = 0.0;      ///< frames, relative to the key (negative on the left)
  double ordinate = 0.0;      ///< in the curve's unit, relative to the key's value
  int line = 0;
};

/// `Key frame= value=`, with its optional tangents.
struct XarKey {
  long long frame = 0;
  double value = 0.0;
  std::optional<XarTangent> left;
  std::optional<XarTangent> right;
  int line = 0;
};

/// `ActuatorCurve actuator= mute= unit=` and its keys in file order.
struct XarCurve {
  std::string actuator;
  bool mute = false;
  long long unit = -1;  ///< 0 degrees, 1 hands 0..1, -1 undefined (also when absent)
  std::vector<XarKey> keys;
  int line = 0;
};

struct XarDiagram;

/// `Timeline enable= fps= start_frame= end_frame=`: its curves (from its ActuatorList) and the
/// diagram of each BehaviorKeyframe of each BehaviorLayer, in file order.
struct XarTimeline {
  bool enabled = false;
  long long fps = 0;
  long long start_frame = 0;  ///< 0 when absent, as the runtime reads it
  long long end_frame = -1;   ///< -1: up to the last key
  std::vector<XarCurve> curves;
  std::vector<XarDiagram> keyframe_diagrams;
  int line = 0;
};

/// An `Input` or `Output` of a box.
struct XarPort {
  std::string name;
  long long id = 0;
  long long nature = -1;  ///< -1 when absent
};

/// `Link outputowner= indexofoutput= inputowner= indexofinput=`; owner 0 is the enclosing box.
struct XarLink {
  long long output_owner = 0;
  long long output = 0;
  long long input_owner = 0;
  long long input = 0;
  int line = 0;
};

/// A `Box`: its ports, its timelines, and any Diagram directly inside it.
struct XarBox {
  std::string name;
  long long id = 0;
  std::vector<XarPort> inputs;
  std::vector<XarPort> outputs;
  std::vector<XarTimeline> timelines;
  std::vector<XarDiagram> diagrams;
  int line = 0;
};

/// A `Diagram`: boxes and the links between them.
struct XarDiagram {
  std::vector<XarBox> boxes;
  std::vector<XarLink> links;
  int line = 0;
};

/// A behavior file: the root box of `ChoregrapheProject`.
struct XarBehavior {
  XarBox root;
};

/// Reads a `.xar`. Error "<source>:<line>: ..." for malformed XML, a root element other than
/// ChoregrapheProject, no root Box, or an attribute that is not the number it must be (naming
/// the box path and the element).
Result<XarBehavior> ParseXar(std::string_view text, const std::string& source);

/// `BehaviorDescription name= src= xar=` of a project.
struct PmlBehavior {
  std::string name;
  std::string src;  ///< the behavior's folder, relative to the project ("." or "" for its own)
  std::string xar;  ///< the behavior file in that folder
  int line = 0;
};

/// A project file (`.pml`): `Package name=` and its behaviors.
struct PmlProject {
  std::string name;
  std::vector<PmlBehavior> behaviors;
};

/// Reads a `.pml`. Error naming the file and line for malformed XML or a root other than Package.
Result<PmlProject> ParsePml(std::string_view text, const std::string& source);

}  // namespace odori::space::choregraphe
