#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "common/result.h"

namespace odori::app {

/// What a subcommand does once CLI11 has checked its arguments; returns the exit code.
using Action = std::function<int()>;

/// `odori space ...`: the memory dance space.
void AddSpaceCommands(CLI::App& app, Action* action);
/// `odori render ...`: off-screen pictures.
void AddRenderCommands(CLI::App& app, Action* action);
/// `odori play ...`: routines danced in physics.
void AddPlayCommands(CLI::App& app, Action* action);
/// `odori serve`: the choreography server.
void AddServeCommands(CLI::App& app, Action* action);
/// `odori session ...`: stored sessions: replay, export.
void AddSessionCommands(CLI::App& app, Action* action);
/// `odori compose`: routines composed from scored postures by Sarsa and Softmax.
void AddComposeCommands(CLI::App& app, Action* action);
/// `odori observe`: dance elements learned from motion capture and music.
void AddObserveCommands(CLI::App& app, Action* action);
/// `odori robot ...`: robot models.
void AddRobotCommands(CLI::App& app, Action* action);

/// Prints "odori: error: <error>" on stderr and returns the exit code for a failed command.
int ReportError(const Error& error);

}  // namespace odori::app
