// odori: the choreography server's single executable; subcommands wire the libraries together.
#include <cstdio>
#include <exception>

#include "clients/cli/commands.h"
#include "server/app/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"odori - interactive choreography for humanoid dancing robots", "odori"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "odori 0.1.0");
  odori::app::Action action;
  odori::app::AddSpaceCommands(app, &action);
  odori::app::AddRenderCommands(app, &action);
  odori::app::AddPlayCommands(app, &action);
  odori::app::AddComposeCommands(app, &action);
  odori::app::AddObserveCommands(app, &action);
  odori::app::AddRobotCommands(app, &action);
  odori::app::AddServeCommands(app, &action);
  odori::app::AddSessionCommands(app, &action);
  odori::client::AddClientCommands(app, &action);
  odori::client::AddBotCommands(app, &action);
  // CLI11 would only say "a subcommand is required" for a misspelt command; name it instead.
  auto is_command = [&](const char* name) {
    for (const CLI::App* sub : app.get_subcommands({}))
      if (sub->check_name(name)) return true;
    return false;
  };
  if (argc > 1 && argv[1][0] != '-' && !is_command(argv[1])) {
    std::fprintf(stderr,
                 "odori: error: unknown command '%s' (commands: space, render, play, robot, serve, "
                 "session, client, bots; see --help)\n",
                 argv[1]);
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return action ? action() : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "odori: error: %s\n", e.what());
    return 1;
  }
}
