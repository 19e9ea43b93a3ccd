#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace odori::client {

/// What a subcommand does once CLI11 has checked its arguments; returns the exit code.
using Action = std::function<int()>;

/// `odori client ...`: the protocol from a terminal or a script, JSON in and out.
void AddClientCommands(CLI::App& app, Action* action);
/// `odori bots ...`: simulated evaluators that join a session and score it.
void AddBotCommands(CLI::App& app, Action* action);

}  // namespace odori::client
