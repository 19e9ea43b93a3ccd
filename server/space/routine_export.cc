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

// Robot values of every step's posture, or an error naming the step.
Result<std::vector<std::vector<double>>> StepValues(const DanceSpace& space, const Routine& r) {
  if (r.steps.empty()) return Fail("routine '" + r.name + "'", "has no steps");
  std::vector<std::vector<double>> out;
  for (std::size_t s = 0; s < r.steps.size(); ++s) {
    const Posture* p = space.FindPosture(r.steps[s].posture);
    if (!p)
      return Fail("routine '" + r.name + "', step " + std::to_string(s),
                  "posture " + std::to_string(r.steps[s].posture) + " is not in the space");
    out.push_back(space.PostureRobotValues(*p));
  }
  return out;
}

// Webots pose names may not contain commas.
std::string PoseName(std::string name) {
  for (char& c : name)
    if (c == ',' || c == '\n' || c == '\r') c = '_';
  return name;
}

}  // namespace

Result<std::string> ExportWebotsMotion(const DanceSpace& space, const Routine& routine,
                                       const ExportOptions& options) {
  auto values = StepValues(space, routine);
  if (!values.ok()) return values.error();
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
  for (std::size_t s = 0; s < routine.steps.size(); ++s) {
    const Posture* p = space.FindPosture(routine.steps[s].posture);
    out << FormatMotionTime(options.lead_in + routine.steps[s].time) << ','
        << PoseName(p->name.empty() ? "Pose" + std::to_string(s + 1) : p->name);
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const int repeat = IsHand(joints[j].name) ? 8 : 1;
      for (int i = 0; i < repeat; ++i) out << ',' << Rad((*values)[s][j]);
    }
    out << '\n';
  }
  return out.str();
}

Result<std::string> ExportNaoqiScript(const DanceSpace& space, const Routine& routine,
                                      const ExportOptions& options) {
  auto values = StepValues(space, routine);
  if (!values.ok()) return values.error();
  const auto& joints = space.joints();
  std::ostringstream out;
  out << "#!/usr/bin/env python\n"
      << "# -*- coding: utf-8 -*-\n"
      << "\"\"\"Plays the odori routine '" << routine.name << "' on a NAO (NAOqi 2.x).\n\n"
      << "    python "
      << "play_routine.py --ip <robot address> [--port 9559]\n\n"
      << "Joint values are radians (LHand/RHand: 0 closed .. 1 open); times are seconds.\n"
      << "\"\"\"\n"
      << "import argparse\n\n"
      << "NAMES = [";
  for (std::size_t j = 0; j < joints.size(); ++j)
    out << (j ? ", " : "") << '"' << joints[j].name << '"';
  out << "]\n\nTIMES = [";
  for (std::size_t s = 0; s < routine.steps.size(); ++s)
    out << (s ? ", " : "") << Rad(options.lead_in + routine.steps[s].time);
  out << "]\n\n# ANGLES[j][s]: joint NAMES[j] at TIMES[s]\nANGLES = [\n";
  for (std::size_t j = 0; j < joints.size(); ++j) {
    out << "    [";
    for (std::size_t s = 0; s < routine.steps.size(); ++s)
      out << (s ? ", " : "") << Rad((*values)[s][j]);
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

}  // namespace odori::space
