#pragma once

// What a render worker process and its parent say to each other over a local socket: a scene to
// draw (with its camera and settings), then the picture or an error. Both ends are the same
// build on the same machine, so numbers travel in the machine's own layout; each message is a
// frame: its length (8 bytes) and its bytes. A mesh's triangles cross once per worker: the
// parent keeps count of what its worker holds (SentMeshes), sends only meshes the worker lacks
// and tells it which to drop; items refer to meshes by id.

#include <cstdint>
#include <list>
#include <memory>
#include <span>
#include <unordered_map>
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

/// The parent's count of the meshes its worker holds: ids and sizes, least recently drawn first.
/// Past the byte budget, meshes the scene being sent does not use are dropped from the worker.
class SentMeshes {
 public:
  static constexpr std::size_t kDefaultBudgetBytes = 128u << 20;
  explicit SentMeshes(std::size_t budget_bytes = kDefaultBudgetBytes) : budget_(budget_bytes) {}

  /// The worker holds nothing (it was just started or replaced, or misread a request): the next
  /// request sends every mesh it uses and tells the worker to drop whatever it had.
  void Clear();
  [[nodiscard]] bool holds(std::uint64_t id) const { return where_.count(id) > 0; }
  [[nodiscard]] std::size_t bytes() const { return bytes_; }
  [[nodiscard]] std::size_t count() const { return where_.size(); }

 private:
  friend std::vector<std::uint8_t> EncodeRenderRequest(const Scene&, const Camera&,
                                                       const RenderSettings&, SentMeshes*);
  struct Held {
    std::uint64_t id;
    std::size_t bytes;
  };
  std::size_t budget_;
  std::size_t bytes_ = 0;
  bool restart_ = true;  // the worker may hold meshes this count does not know
  std::list<Held> lru_;  // least recently drawn first
  std::unordered_map<std::uint64_t, std::list<Held>::iterator> where_;
};

/// The meshes a worker holds, by id, as its parent sent them.
class ReceivedMeshes {
 public:
  [[nodiscard]] std::size_t count() const { return meshes_.size(); }
  [[nodiscard]] bool holds(std::uint64_t id) const { return meshes_.count(id) > 0; }

 private:
  friend Result<RenderRequest> DecodeRenderRequest(std::span<const std::uint8_t>, ReceivedMeshes*);
  std::unordered_map<std::uint64_t, std::shared_ptr<const robot::TriangleMesh>> meshes_;
};

/// A request for a worker that holds what `sent` says it holds, which is then updated to what
/// it will hold after this request. Without `sent`, every mesh the scene uses travels in it.
std::vector<std::uint8_t> EncodeRenderRequest(const Scene& scene, const Camera& camera,
                                              const RenderSettings& settings,
                                              SentMeshes* sent = nullptr);
/// Reads a request, taking the meshes it brings into `held` and dropping those it says to drop
/// (without `held`, the request must bring every mesh it uses). Error naming what is short, out
/// of range or missing (a mesh id neither held nor sent); `held` is then left as it was.
Result<RenderRequest> DecodeRenderRequest(std::span<const std::uint8_t> bytes,
                                          ReceivedMeshes* held = nullptr);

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
