#pragma once

#include <string>

namespace odori::service {

/// An answer to an HTTP request the service handles (images, exports, health, metrics).
struct HttpReply {
  int status = 200;
  std::string content_type = "text/plain; charset=utf-8";
  std::string body;
};

}  // namespace odori::service
