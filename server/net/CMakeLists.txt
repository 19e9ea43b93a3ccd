# server/net: the network front of the server (Boost.Beast, kept to one file: it is slow to
# compile).
find_package(Boost 1.81 REQUIRED)
odori_library(odori_net
  SOURCES web_server.cc byte_range.cc
  PUBLIC_DEPS odori_common odori_service
  PRIVATE_DEPS Boost::headers Threads::Threads)
