#pragma once

#include <vector>

#include "protocol/messages.h"

namespace odori::protocol::testing {

/// One of every client message, with optional fields filled in.
inline std::vector<ClientMessage> ClientSamples() {
  SessionCreate create{
      "r2",
      "nao-tibetan-tap",
      {"L1", "L2"},
      12,
      5,
      18446744073709551615ull,
      {{"basic feature retention", 1, 10, "keeps the base posture's style"}, {"innovation", 1, 10}},
      3};
  create.base = 13;
  create.practice = 2;
  create.reference = true;
  create.repeats = 1;
  create.machine = {true, 0.7, 0.25, 3};
  // A routine session: no limbs.
  SessionCreate routines;
  routines.id = "r11";
  routines.space = "nao-tibetan-tap";
  routines.population = 4;
  routines.generations = 3;
  routines.seed = 9;
  routines.routines = {true, 5, 0.25, 0.4, 0.8, 1.5, 0.2, 50};
  // A routine session on a song of the server's music folder.
  SessionCreate music = routines;
  music.id = "r12";
  music.routines.music = "tibetan-bells_120bpm.mp3";
  return {Hello{"r1", kProtocolVersion, "op-token", "odori-cli 0.1"},
          create,
          SessionControl{"r3", "s1", SessionControl::Action::kPause},
          SessionGet{"r4", "s1"},
          SessionList{"r5"},
          InviteCreate{"r6", "s1", "Ms. Tanaka"},
          InviteRevoke{"r7", "s1", "inv-3"},
          ScoreSubmit{"r8",
                      "s1",
                      "c-17",
                      "k-1",
                      "k-0",
                      {{"innovation", 7}, {"basic feature retention", 9}},
                      "graceful arms"},
          EventsResume{"r9", "s1", 41},
          SpaceList{"r10"},
          routines,
          music};
}

}  // namespace odori::protocol::testing
