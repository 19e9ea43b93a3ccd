// Any bytes as a client frame: the codec never crashes, whatever it accepts it writes back as a
// frame it accepts again, as the same request, and a score.submit read without a JSON tree is
// exactly what reading it through one gives.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "protocol/codec.h"
#include "protocol/plain_score_frame.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view frame(reinterpret_cast<const char*>(data), size);
  if (auto plain = odori::protocol::ReadPlainScoreSubmit(frame)) {
    auto tree = odori::protocol::ParseClientMessageThroughTree(frame);
    if (!std::holds_alternative<odori::protocol::ClientMessage>(tree) ||
        odori::protocol::Serialize(std::get<odori::protocol::ClientMessage>(tree)) !=
            odori::protocol::Serialize(odori::protocol::ClientMessage{*plain}))
      std::abort();
  }
  for (const std::size_t limit : {std::size_t{64 * 1024}, std::size_t{512}}) {
    odori::protocol::Limits limits;
    limits.max_frame_bytes = limit;
    auto parsed = odori::protocol::ParseClientMessage(frame, limits);
    if (auto* rejection = std::get_if<odori::protocol::Rejection>(&parsed)) {
      if (rejection->message.empty()) std::abort();  // every refusal says why
      (void)odori::protocol::Serialize(odori::protocol::ToErrorReply(*rejection));
      continue;
    }
    const auto& message = std::get<odori::protocol::ClientMessage>(parsed);
    const std::string again = odori::protocol::Serialize(message);
    auto reparsed = odori::protocol::ParseClientMessage(again, odori::protocol::Limits{});
    if (!std::holds_alternative<odori::protocol::ClientMessage>(reparsed)) std::abort();
    const auto& second = std::get<odori::protocol::ClientMessage>(reparsed);
    if (second.index() != message.index() ||
        odori::protocol::RequestId(second) != odori::protocol::RequestId(message))
      std::abort();
  }
  return 0;
}
