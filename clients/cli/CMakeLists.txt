# clients/cli: `odori client` and `odori bots`. ws_transport.cc is the only file here with
# Boost.Beast in it (slow to compile); the protocol logic above it has none.
find_package(Boost 1.81 REQUIRED)
odori_library(odori_client
  SOURCES ws_transport.cc protocol_client.cc
  PUBLIC_DEPS odori_common nlohmann_json::nlohmann_json
  PRIVATE_DEPS Boost::headers Threads::Threads)

odori_library(odori_cli_commands
  SOURCES client_commands.cc bot_commands.cc
  PUBLIC_DEPS CLI11::CLI11
  PRIVATE_DEPS odori_client odori_bots nlohmann_json::nlohmann_json)
