#include "server/space/choregraphe_export.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace odori::space {
namespace {

// Text for an XML attribute or element.
std::string Escaped(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      case '\n':
        out += "&#x0A;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Six significant digits, as Choregraphe writes values ("-22.3", "4.82967e-06").
std::string Value(double v) {
  if (v == 0.0) return "0";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// The four ports Choregraphe gives every box, indented for a box at `indent`.
std::string StandardPorts(const std::string& indent) {
  return indent +
         "<Input name=\"onLoad\" type=\"1\" type_size=\"1\" nature=\"0\" inner=\"1\" "
         "tooltip=\"Signal sent when diagram is loaded.\" id=\"1\" />\n" +
         indent +
         "<Input name=\"onStart\" type=\"1\" type_size=\"1\" nature=\"2\" inner=\"0\" "
         "tooltip=\"Box behavior starts when a signal is received on this input.\" id=\"2\" />\n" +
         indent +
         "<Input name=\"onStop\" type=\"1\" type_size=\"1\" nature=\"3\" inner=\"0\" "
         "tooltip=\"Box behavior stops when a signal is received on this input.\" id=\"3\" />\n" +
         indent +
         "<Output name=\"onStopped\" type=\"1\" type_size=\"1\" nature=\"1\" inner=\"0\" "
         "tooltip=\"Signal sent when box behavior is finished.\" id=\"4\" />\n";
}

// Text for an XML comment, which may not hold "--".
std::string CommentText(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '-' && !out.empty() && out.back() == '-') continue;
    out += (c == '\n' || c == '<' || c == '>') ? ' ' : c;
  }
  if (!out.empty() && out.back() == '-') out.pop_back();
  return out;
}

std::string EmptyScript(const std::string& indent) {
  return indent + "<script language=\"4\">\n" + indent + "    <content>\n" + indent +
         "        <![CDATA[]]>\n" + indent + "    </content>\n" + indent + "</script>\n";
}

}  // namespace

std::string ChoregrapheProjectName(const std::string& routine_name) {
  std::string name;
  for (char c : routine_name) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '-' || c == '_' || c == '.';
    name += keep ? c : '_';
  }
  if (name.empty() || name.front() == '.') name.insert(name.begin(), '_');
  return name;
}

Result<std::vector<ProjectFile>> WriteChoregrapheProject(const DanceSpace& space,
                                                         const SampledMotion& motion,
                                                         const ExportOptions& options) {
  if (motion.times.empty()) return Fail("routine '" + motion.name + "'", "has no frames to export");
  if (motion.values.size() != motion.times.size())
    return Fail("routine '" + motion.name + "'", "frames and times differ in number");
  // Each frame's key: on the 25 fps grid, from frame 1, never two on one frame.
  std::vector<long long> frames;
  for (std::size_t s = 0; s < motion.times.size(); ++s) {
    if (motion.values[s].size() != space.joints().size())
      return Fail("routine '" + motion.name + "', frame " + std::to_string(s),
                  "has " + std::to_string(motion.values[s].size()) + " values for " +
                      std::to_string(space.joints().size()) + " joints");
    long long frame = std::llround((options.lead_in + motion.times[s]) * kChoregrapheFps);
    frame = std::max(frame, frames.empty() ? 1LL : frames.back() + 1);
    frames.push_back(frame);
  }
  const std::vector<std::vector<double>>& values = motion.values;
  const std::string name = ChoregrapheProjectName(motion.name);
  const std::string title = Escaped(motion.name);

  std::ostringstream xar;
  xar << "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n";
  for (const std::string& note : motion.notes) xar << "<!-- " << CommentText(note) << " -->\n";
  xar << "<ChoregrapheProject xmlns=\"http://www.aldebaran-robotics.com/schema/choregraphe/"
         "project.xsd\" xar_version=\"3\">\n"
      << "    <Box name=\"root\" id=\"-1\" localization=\"8\" tooltip=\"Root box of "
         "Choregraphe&apos;s behavior. Highest level possible.\" x=\"0\" y=\"0\">\n"
      << "        <bitmap>media/images/box/root.png</bitmap>\n"
      << EmptyScript("        ") << StandardPorts("        ") << "        <Timeline enable=\"0\">\n"
      << "            <BehaviorLayer name=\"behavior_layer1\">\n"
      << "                <BehaviorKeyframe name=\"keyframe1\" index=\"1\">\n"
      << "                    <Diagram>\n"
      << "                        <Box name=\"" << title
      << "\" id=\"1\" localization=\"8\" tooltip=\"The odori routine '" << title << "' ("
      << frames.size() << " keys).\" x=\"200\" y=\"100\">\n"
      << "                            <bitmap>media/images/box/movement/move.png</bitmap>\n"
      << EmptyScript("                            ")
      << StandardPorts("                            ")
      << "                            <Timeline enable=\"1\" fps=\"" << kChoregrapheFps
      << "\" start_frame=\"1\" end_frame=\"-1\" size=\"" << frames.back() << "\">\n"
      << "                                <BehaviorLayer name=\"behavior_layer1\">\n"
      << "                                    <BehaviorKeyframe name=\"keyframe1\" index=\"1\">\n"
      << "                                        <Diagram />\n"
      << "                                    </BehaviorKeyframe>\n"
      << "                                </BehaviorLayer>\n"
      << "                                <ActuatorList model=\"\">\n";
  const auto& joints = space.joints();
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const bool degrees = joints[j].unit == Unit::kDegree;
    xar << "                                    <ActuatorCurve name=\"value\" actuator=\""
        << Escaped(joints[j].name) << "\" recordable=\"0\" mute=\"0\" unit=\"" << (degrees ? 0 : 1)
        << "\">\n";
    for (std::size_t s = 0; s < frames.size(); ++s) {
      // Degrees, or the robot's own 0..1 for hands.
      const double v = degrees ? FromRobot(Unit::kDegree, values[s][j]) : values[s][j];
      xar << "                                        <Key frame=\"" << frames[s] << "\" value=\""
          << Value(v) << "\" />\n";
    }
    xar << "                                    </ActuatorCurve>\n";
  }
  xar << "                                </ActuatorList>\n"
      << "                            </Timeline>\n"
      << "                        </Box>\n"
      << "                        <Link inputowner=\"1\" indexofinput=\"2\" outputowner=\"0\" "
         "indexofoutput=\"2\" />\n"
      << "                        <Link inputowner=\"0\" indexofinput=\"4\" outputowner=\"1\" "
         "indexofoutput=\"4\" />\n"
      << "                    </Diagram>\n"
      << "                </BehaviorKeyframe>\n"
      << "            </BehaviorLayer>\n"
      << "        </Timeline>\n"
      << "    </Box>\n"
      << "</ChoregrapheProject>\n";

  // The package id: lower case letters, digits and dashes, as Choregraphe makes them.
  std::string uuid = "odori-";
  for (char c : name)
    uuid += (c >= 'A' && c <= 'Z')                               ? static_cast<char>(c - 'A' + 'a')
            : ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9')) ? c
                                                                 : '-';
  std::ostringstream manifest;
  manifest << "<?xml version='1.0' encoding='UTF-8'?>\n"
           << "<package uuid=\"" << uuid << "\" version=\"0.0.1\">\n"
           << "    <names>\n"
           << "        <name lang=\"en_US\">" << title << "</name>\n"
           << "    </names>\n"
           << "    <supportedLanguages>\n"
           << "        <language>en_US</language>\n"
           << "    </supportedLanguages>\n"
           << "    <descriptionLanguages>\n"
           << "        <language>en_US</language>\n"
           << "    </descriptionLanguages>\n"
           << "    <contents>\n"
           << "        <behaviorContent path=\"behavior_1\">\n"
           << "            <userRequestable />\n"
           << "            <nature>interactive</nature>\n"
           << "            <permissions />\n"
           << "        </behaviorContent>\n"
           << "    </contents>\n"
           << "</package>\n";

  std::ostringstream pml;
  pml << "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
      << "<Package name=\"" << Escaped(name) << "\" format_version=\"4\">\n"
      << "    <Manifest src=\"manifest.xml\" />\n"
      << "    <BehaviorDescriptions>\n"
      << "        <BehaviorDescription name=\"behavior\" src=\"behavior_1\" xar=\"behavior.xar\" "
         "/>\n"
      << "    </BehaviorDescriptions>\n"
      << "    <Dialogs />\n"
      << "    <Resources />\n"
      << "    <Topics />\n"
      << "    <IgnoredPaths />\n"
      << "</Package>\n";

  return std::vector<ProjectFile>{{name + ".pml", pml.str()},
                                  {"manifest.xml", manifest.str()},
                                  {"behavior_1/behavior.xar", xar.str()}};
}

Result<std::vector<ProjectFile>> ExportChoregrapheProject(const DanceSpace& space,
                                                          const Routine& routine,
                                                          const ExportOptions& options) {
  ODORI_ASSIGN_OR_RETURN(motion, RoutineKeyframes(space, routine));
  return WriteChoregrapheProject(space, motion, options);
}

}  // namespace odori::space
