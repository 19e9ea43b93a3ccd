#include "server/space/routine_export.h"

#include <cstdio>
#include <sstream>

#include "server/space/demonstration.h"

namespace odori::space {
namespace {

std::string Rad(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

bool IsHand(const std::string& joint) { return joint == "LHand" || joint == "RHand"; }

// A motion has frames, increasing times and one value per space joint in each frame.
Result<void> CheckMotion(const DanceSpace& space, const SampledMotion& m) {
  if (m.times.empty()) return Fail("routine '" + m.name + "'", "has no frames to export");
  if (m.values.size() != m.times.size() ||
      (!m.frame_names.empty() && m.frame_names.size() != m.times.size()))
    return Fail("routine '" + m.name + "'", "frames and times differ in number");
  for (std::size_t f = 0; f < m.values.size(); ++f) {
    if (m.values[f].size() != space.joints().size())
      return Fail("routine '" + m.name + "', frame " + std::to_string(f),
                  "has " + std::to_string(m.values[f].size()) + " values for " +
                      std::to_string(space.joints().size()) + " joints");
    if (f > 0 && !(m.times[f] > m.times[f - 1]))
      return Fail("routine '" + m.name + "', frame " + std::to_string(f), "time does not increase");
  }
  return {};
}

std::string FrameName(const SampledMotion& m, std::size_t f) {
  return m.frame_names.empty() ? "Frame" + std::to_string(f + 1) : m.frame_names[f];
}

// Text safe inside the script's docstring: no quote run or backslash ends it early.
std::string PythonText(const std::string& text) {
  std::string out;
  for (char c : text) out += (c == '"' || c == '\\') ? '\'' : (c == '\n' ? ' ' : c);
  return out;
}

// Webots pose names may not contain commas.
std::string PoseName(std::string name) {
  for (char& c : name)
    if (c == ',' || c == '\n' || c == '\r') c = '_';
  return name;
}

}  // namespace

Result<SampledMotion> RoutineKeyframes(const DanceSpace& space, const Routine& r) {
  if (r.steps.empty()) return Fail("routine '" + r.name + "'", "has no steps");
  SampledMotion m;
  m.name = r.name;
  for (std::size_t s = 0; s < r.steps.size(); ++s) {
    const Posture* p = space.FindPosture(r.steps[s].posture);
    if (!p)
      return Fail("routine '" + r.name + "', step " + std::to_string(s),
                  "posture " + std::to_string(r.steps[s].posture) + " is not in the space");
    m.times.push_back(r.steps[s].time);
    m.values.push_back(space.PostureRobotValues(*p));
    m.frame_names.push_back(p->name.empty() ? "Pose" + std::to_string(s + 1) : p->name);
  }
  return m;
}

Result<std::string> WriteWebotsMotion(const DanceSpace& space, const SampledMotion& motion,
                                      const ExportOptions& options) {
  ODORI_TRY(CheckMotion(space, motion));
  const auto& joints = space.joints();
  std::ostringstream out;
  out << "#WEBOTS_MOTION,V1.0";
  for (const JointDomain& k : joints) {
    if (IsHand(k.name)) {
      for (int i = 1; i <= 8; ++i) out << ',' << k.name[0] << "Phalanx" << i;
    } else {
      out << ',' << k.name;
    }
  }
  out << '\n';
  for (std::size_t s = 0; s < motion.times.size(); ++s) {
    out << FormatMotionTime(options.lead_in + motion.times[s]) << ','
        << PoseName(FrameName(motion, s));
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const int repeat = IsHand(joints[j].name) ? 8 : 1;
      for (int i = 0; i < repeat; ++i) out << ',' << Rad(motion.values[s][j]);
    }
    out << '\n';
  }
  return out.str();
}

Result<std::string> WriteNaoqiScript(const DanceSpace& space, const SampledMotion& motion,
                                     const ExportOptions& options) {
  ODORI_TRY(CheckMotion(space, motion));
  const auto& joints = space.joints();
  std::ostringstream out;
  out << "#!/usr/bin/env python\n"
      << "# -*- coding: utf-8 -*-\n"
      << "\"\"\"Plays the odori routine '" << PythonText(motion.name)
      << "' on a NAO (NAOqi 2.x).\n\n";
  for (const std::string& note : motion.notes) out << PythonText(note) << "\n";
  if (!motion.notes.empty()) out << "\n";
  out << "    python "
      << "play_routine.py --ip <robot address> [--port 9559]\n\n"
      << "Joint values are radians (LHand/RHand: 0 closed .. 1 open); times are seconds.\n"
      << "\"\"\"\n"
      << "import argparse\n\n"
      << "NAMES = [";
  for (std::size_t j = 0; j < joints.size(); ++j)
    out << (j ? ", " : "") << '"' << joints[j].name << '"';
  out << "]\n\nTIMES = [";
  for (std::size_t s = 0; s < motion.times.size(); ++s)
    out << (s ? ", " : "") << Rad(options.lead_in + motion.times[s]);
  out << "]\n\n# ANGLES[j][s]: joint NAMES[j] at TIMES[s]\nANGLES = [\n";
  for (std::size_t j = 0; j < joints.size(); ++j) {
    out << "    [";
    for (std::size_t s = 0; s < motion.times.size(); ++s)
      out << (s ? ", " : "") << Rad(motion.values[s][j]);
    out << "],  # " << joints[j].name << "\n";
  }
  out << "]\n\n"
      << "\n"
      << "def motion_proxy(ip, port):\n"
      << "    try:\n"
      << "        from naoqi import ALProxy\n"
      << "        return ALProxy(\"ALMotion\", ip, port)\n"
      << "    except ImportError:\n"
      << "        import qi\n"
      << "        session = qi.Session()\n"
      << "        session.connect(\"tcp://%s:%d\" % (ip, port))\n"
      << "        return session.service(\"ALMotion\")\n"
      << "\n\n"
      << "def main():\n"
      << "    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])\n"
      << "    parser.add_argument(\"--ip\", required=True, help=\"robot address\")\n"
      << "    parser.add_argument(\"--port\", type=int, default=9559)\n"
      << "    args = parser.parse_args()\n"
      << "    motion = motion_proxy(args.ip, args.port)\n"
      << "    motion.wakeUp()\n"
      << "    times = [list(TIMES) for _ in NAMES]\n"
      << "    motion.angleInterpolation(NAMES, ANGLES, times, True)\n"
      << "\n\n"
      << "if __name__ == \"__main__\":\n"
      << "    main()\n";
  return out.str();
}

Result<std::string> ExportWebotsMotion(const DanceSpace& space, const Routine& routine,
                                       const ExportOptions& options) {
  ODORI_ASSIGN_OR_RETURN(motion, RoutineKeyframes(space, routine));
  return WriteWebotsMotion(space, motion, options);
}

Result<std::string> ExportNaoqiScript(const DanceSpace& space, const Routine& routine,
                                      const ExportOptions& options) {
  ODORI_ASSIGN_OR_RETURN(motion, RoutineKeyframes(space, routine));
  return WriteNaoqiScript(space, motion, options);
}

}  // namespace odori::space
