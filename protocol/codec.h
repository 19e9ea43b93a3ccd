#pragma once

#include <string>
#include <string_view>
#include <variant>

#include "protocol/messages.h"

namespace odori::protocol {

/// Reads one client text frame (docs/PROTOCOL.md). Never throws: a frame over the size limit,
/// text that is not JSON, a missing, extra or mistyped field, an out-of-range number or an
/// unknown type each give a Rejection with its code and the field's name. No socket code here.
std::variant<ClientMessage, Rejection> ParseClientMessage(std::string_view frame,
                                                          const Limits& limits = {});
/// The same, always through a JSON tree: what ParseClientMessage does with every frame that is
/// not a plain score.submit (plain_score_frame.h). For tests that hold the two to each other.
std::variant<ClientMessage, Rejection> ParseClientMessageThroughTree(std::string_view frame,
                                                                     const Limits& limits = {});

/// Server messages as JSON text frames. Precondition: result_json / data_json are JSON objects
/// (they are built by the server, not read from clients).
std::string Serialize(const Welcome& message);
std::string Serialize(const Result& message);
std::string Serialize(const ErrorReply& message);
std::string Serialize(const Event& message);

/// The error reply a rejected frame gets.
ErrorReply ToErrorReply(const Rejection& rejection);

/// Client messages as JSON text (for clients and tests); ParseClientMessage reads them back.
std::string Serialize(const ClientMessage& message);

}  // namespace odori::protocol
