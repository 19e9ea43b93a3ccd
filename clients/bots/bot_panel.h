#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "clients/bots/simulated_evaluator.h"
#include "common/result.h"

namespace odori::bots {

/// A panel of simulated evaluators that join a session over the real protocol and score what
/// they are given, as people would, until the session finishes or closes.
struct BotOptions {
  std::string url = "ws://127.0.0.1:8080/ws";
  std::string session;
  std::string operator_token;               ///< to invite the bots (unless tokens are given)
  std::vector<std::string> evaluator_tokens;  ///< invitations to use instead of new ones
  int count = 3;
  std::uint64_t seed = 1;
  EvaluatorProfile profile;
  double bias_spread = 0.1;
  /// The space's element coordinates, for a taste that is smooth in the joint values (the
  /// bots then judge postures as people do: by how they look, not by their ids).
  std::shared_ptr<const ElementCoordinates> coordinates;
  std::chrono::milliseconds think{0};       ///< pause before each score
  std::chrono::milliseconds timeout{600000};  ///< the longest silence a bot waits through
};

struct BotReport {
  std::string name;
  std::string evaluator;
  int scores = 0;       ///< acknowledged by the server
  int generations = 0;  ///< generations it scored in
  std::string error;    ///< why it stopped early, if it did
};

/// Runs the panel, one thread per bot, and reports on each. Error when the bots cannot be
/// invited (no such session, a bad operator token).
Result<std::vector<BotReport>> RunBots(const BotOptions& options);

}  // namespace odori::bots
