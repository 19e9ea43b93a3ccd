#pragma once

// Choregraphe behaviors written for tests from the format's documented structure
// (/work/shared/corpus/CHOREGRAPHE.md): root box, Timeline boxes, curves, keys, links.
#include <string>
#include <utility>
#include <vector>

namespace odori::space::testing {

inline const std::string kOldNamespace =
    "http://www.aldebaran-robotics.com/schema/choregraphe/project.xsd";
inline const std::string kNewNamespace =
    "http://www.ald.softbankrobotics.com/schema/choregraphe/project.xsd";

/// One ActuatorCurve: its keys as (frame, value), or `raw_keys` (Key elements as written).
struct XarCurveSpec {
  XarCurveSpec(std::string actuator_name, std::vector<std::pair<int, double>> frame_values,
               int curve_unit = 0, bool muted = false, std::string raw = "")
      : actuator(std::move(actuator_name)),
        keys(std::move(frame_values)),
        unit(curve_unit),
        mute(muted),
        raw_keys(std::move(raw)) {}
  std::string actuator;
  std::vector<std::pair<int, double>> keys;
  int unit = 0;
  bool mute = false;
  std::string raw_keys;
};

inline std::string XarCurves(const std::vector<XarCurveSpec>& curves) {
  std::string out;
  for (const XarCurveSpec& c : curves) {
    out += "<ActuatorCurve name=\"value\" actuator=\"" + c.actuator + "\" mute=\"" +
           (c.mute ? "1" : "0") + "\" unit=\"" + std::to_string(c.unit) + "\">\n";
    for (const auto& [frame, value] : c.keys)
      out += "  <Key frame=\"" + std::to_string(frame) + "\" value=\"" + std::to_string(value) +
             "\" />\n";
    out += c.raw_keys;
    out += "</ActuatorCurve>\n";
  }
  return out;
}

/// The ports Choregraphe gives a box: onLoad 1, onStart 2, onStop 3 (inputs), onStopped 4.
inline std::string XarPorts() {
  return R"(<Input name="onLoad" type="1" type_size="1" nature="0" inner="1" tooltip="" id="1" />
<Input name="onStart" type="1" type_size="1" nature="2" inner="0" tooltip="" id="2" />
<Input name="onStop" type="1" type_size="1" nature="3" inner="0" tooltip="" id="3" />
<Output name="onStopped" type="1" type_size="1" nature="1" inner="0" tooltip="" id="4" />
)";
}

/// A Timeline box: its curves, and (optionally) the boxes and links of a BehaviorKeyframe.
inline std::string XarTimelineBox(const std::string& name, int id, const std::string& curves,
                                  const std::string& timeline_attributes =
                                      R"(enable="1" fps="25" start_frame="1" end_frame="-1")",
                                  const std::string& keyframe_diagram = "") {
  return "<Box name=\"" + name + "\" id=\"" + std::to_string(id) +
         "\" localization=\"8\" tooltip=\"\" x=\"10\" y=\"10\">\n"
         "<bitmap>media/images/box/movement/move.png</bitmap>\n"
         "<script language=\"4\"><content><![CDATA[]]></content></script>\n" +
         XarPorts() + "<Timeline " + timeline_attributes + " size=\"100\">\n" +
         "<BehaviorLayer name=\"behavior_layer1\">\n"
         "<BehaviorKeyframe name=\"keyframe1\" index=\"1\">\n<Diagram>\n" +
         keyframe_diagram +
         "</Diagram>\n</BehaviorKeyframe>\n</BehaviorLayer>\n"
         "<ActuatorList model=\"nao\">\n" +
         curves + "</ActuatorList>\n</Timeline>\n</Box>\n";
}

/// A box with a flow diagram only (Timeline enable="0"), e.g. a pose box or a Play Sound.
inline std::string XarFlowBox(const std::string& name, int id, const std::string& diagram = "") {
  return "<Box name=\"" + name + "\" id=\"" + std::to_string(id) +
         "\" localization=\"8\" tooltip=\"\" x=\"10\" y=\"10\">\n" + XarPorts() +
         "<Timeline enable=\"0\">\n<BehaviorLayer name=\"behavior_layer1\">\n"
         "<BehaviorKeyframe name=\"keyframe1\" index=\"1\">\n<Diagram>\n" +
         diagram + "</Diagram>\n</BehaviorKeyframe>\n</BehaviorLayer>\n</Timeline>\n</Box>\n";
}

/// `Link`: from output `output` of box `output_owner` to input `input` of box `input_owner`
/// (owner 0: the enclosing box, whose inputs feed the diagram).
inline std::string XarLink(int output_owner, int output, int input_owner, int input) {
  return "<Link inputowner=\"" + std::to_string(input_owner) + "\" indexofinput=\"" +
         std::to_string(input) + "\" outputowner=\"" + std::to_string(output_owner) +
         "\" indexofoutput=\"" + std::to_string(output) + "\" />\n";
}

/// A behavior file whose root box's diagram holds `diagram` (boxes and links).
inline std::string XarBehavior(const std::string& diagram, const std::string& ns = kOldNamespace) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<ChoregrapheProject xmlns=\"" + ns +
         "\" xar_version=\"3\">\n"
         "<Box name=\"root\" id=\"-1\" localization=\"8\" tooltip=\"Root box\" x=\"0\" y=\"0\">\n"
         "<bitmap>media/images/box/root.png</bitmap>\n" +
         XarPorts() +
         "<Timeline enable=\"0\">\n<BehaviorLayer name=\"behavior_layer1\">\n"
         "<BehaviorKeyframe name=\"keyframe1\" index=\"1\">\n<Diagram>\n" +
         diagram + "</Diagram>\n</BehaviorKeyframe>\n</BehaviorLayer>\n</Timeline>\n</Box>\n" +
         "</ChoregrapheProject>\n";
}

/// A project file listing behaviors by (folder, file).
inline std::string PmlProjectFile(const std::string& name,
                                  const std::vector<std::pair<std::string, std::string>>& xars) {
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<Package name=\"" + name +
                    "\" format_version=\"4\">\n<Manifest src=\"manifest.xml\" />\n"
                    "<BehaviorDescriptions>\n";
  for (const auto& [src, xar] : xars)
    out += "<BehaviorDescription name=\"behavior\" src=\"" + src + "\" xar=\"" + xar + "\" />\n";
  return out + "</BehaviorDescriptions>\n<Dialogs />\n<Resources />\n</Package>\n";
}

}  // namespace odori::space::testing
