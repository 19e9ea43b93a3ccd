#pragma once

// What a render worker process and its parent say to each other over a local socket: a scene to
// draw (with its camera and settings), then the picture or an error. Both ends are the same
// build on the same machine, so numbers travel in the machine's own layout; each message is a
// frame: its length (8 bytes) and its bytes.

#include <cstdint>
#include <span>
#include <vector>

#include "common/result.h"
#include "renders/image.h"
#include "renders/render_settings.h"
#include "renders/scene.h"

namespace odori::renders {

struct RenderRequest {
  Scene scene;  ///< the items, bounds and markers: what the renderer draws
  Camera camera;
  RenderSettings settings;
};

std::vector<std::uint8_t> EncodeRenderRequest(const Scene& scene, const Camera& camera,
                                              const RenderSettings& settings);
/// Error naming what is short or out of range in a request.
Result<RenderRequest> DecodeRenderRequest(std::span<const std::uint8_t> bytes);

/// Sends one frame; never raises SIGPIPE (a dead peer is an error).
Result<void> SendFrame(int fd, std::span<const std::uint8_t> bytes);
/// The message of a receive that waited past the socket's receive timeout (SO_RCVTIMEO).
inline constexpr const char* kReceiveDeadlinePassed = "no answer before the deadline";

/// Receives one frame of at most max_bytes. Error on end of stream, a read error, a frame
/// larger than max_bytes, or the socket's receive timeout passing.
Result<std::vector<std::uint8_t>> ReceiveFrame(int fd, std::size_t max_bytes);

/// A reply: the picture's header frame then its pixels as a second frame, or one error frame.
Result<void> SendRenderReply(int fd, const Result<Image>& image);
Result<Image> ReceiveRenderReply(int fd);

}  // namespace odori::renders
