#include "renders/render_wire.h"

#include <sys/socket.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <type_traits>
#include <unordered_set>

#include "sim/robot/mesh_file.h"

namespace odori::renders {
namespace {

constexpr std::uint32_t kRequestMagic = 0x4f445251;  // "ODRQ"
constexpr std::uint32_t kReplyMagic = 0x4f445250;    // "ODRP"
constexpr std::size_t kMaxItems = 1 << 16;
constexpr std::size_t kMaxMeshes = 1 << 16;
constexpr std::size_t kMaxHeaderBytes = 1 << 16;

class Writer {
 public:
  template <typename T>
  void Put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const std::uint8_t*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void PutBytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    bytes_.insert(bytes_.end(), p, p + size);
  }
  std::vector<std::uint8_t> Take() { return std::move(bytes_); }

 private:
  std::vector<std::uint8_t> bytes_;
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  template <typename T>
  bool Get(T* value) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (bytes_.size() - at_ < sizeof(T)) return false;
    std::memcpy(value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return true;
  }
  bool GetBytes(void* data, std::size_t size) {
    if (bytes_.size() - at_ < size) return false;
    std::memcpy(data, bytes_.data() + at_, size);
    at_ += size;
    return true;
  }
  [[nodiscard]] bool done() const { return at_ == bytes_.size(); }
  [[nodiscard]] std::size_t remaining() const { return bytes_.size() - at_; }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t at_ = 0;
};

void PutVector3d(Writer* w, const Eigen::Vector3d& v) { w->PutBytes(v.data(), sizeof(double) * 3); }
bool GetVector3d(Reader* r, Eigen::Vector3d* v) {
  return r->GetBytes(v->data(), sizeof(double) * 3);
}

void PutMesh(Writer* w, const robot::TriangleMesh& mesh) {
  w->Put(mesh.id);
  w->Put(static_cast<std::uint32_t>(mesh.vertex_count()));
  w->Put(static_cast<std::uint32_t>(mesh.indices.size()));
  w->Put(static_cast<std::uint32_t>(mesh.parts.size()));
  w->PutBytes(mesh.vertices.data(), mesh.vertices.size() * sizeof(float));
  w->PutBytes(mesh.indices.data(), mesh.indices.size() * sizeof(std::uint32_t));
  for (const robot::TriangleMesh::Part& part : mesh.parts) {
    w->Put(part.first_index);
    w->Put(part.index_count);
    w->Put(static_cast<std::uint8_t>(part.diffuse.has_value()));
    const Eigen::Vector3f rgb = part.diffuse.value_or(Eigen::Vector3f::Zero());
    w->PutBytes(rgb.data(), sizeof(float) * 3);
  }
}

Result<std::shared_ptr<const robot::TriangleMesh>> GetMesh(Reader* r) {
  auto mesh = std::make_shared<robot::TriangleMesh>();
  std::uint32_t vertices = 0, indices = 0, parts = 0;
  if (!r->Get(&mesh->id) || !r->Get(&vertices) || !r->Get(&indices) || !r->Get(&parts))
    return Fail("render request", "ends inside a mesh's header");
  // Sizes are checked against what is left before anything is allocated.
  const std::size_t need = std::size_t{vertices} * 6 * sizeof(float) +
                           std::size_t{indices} * sizeof(std::uint32_t) +
                           std::size_t{parts} * (2 * sizeof(std::uint32_t) + 1 + 3 * sizeof(float));
  if (vertices > robot::kMaxMeshVertices || indices > 3 * robot::kMaxMeshTriangles ||
      parts > indices || need > r->remaining())
    return Fail("render request", "has a mesh larger than its bytes or odori's limits");
  mesh->vertices.resize(std::size_t{vertices} * 6);
  mesh->indices.resize(indices);
  mesh->parts.resize(parts);
  r->GetBytes(mesh->vertices.data(), mesh->vertices.size() * sizeof(float));
  r->GetBytes(mesh->indices.data(), mesh->indices.size() * sizeof(std::uint32_t));
  for (robot::TriangleMesh::Part& part : mesh->parts) {
    std::uint8_t has_diffuse = 0;
    Eigen::Vector3f rgb;
    r->Get(&part.first_index);
    r->Get(&part.index_count);
    r->Get(&has_diffuse);
    r->GetBytes(rgb.data(), sizeof(float) * 3);
    if (has_diffuse) part.diffuse = rgb;
  }
  if (!robot::MeshIsWellFormed(*mesh))
    return Fail("render request", "has a mesh whose indices or parts do not fit its vertices");
  for (std::size_t i = 0; i < mesh->vertex_count(); ++i) mesh->bounds.extend(mesh->position(i));
  mesh->source = "mesh " + std::to_string(mesh->id);
  return std::shared_ptr<const robot::TriangleMesh>(std::move(mesh));
}

Result<void> SendAll(int fd, const void* data, std::size_t size) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  while (size > 0) {
    const ssize_t n = ::send(fd, p, size, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return Fail("render worker", std::string("cannot send: ") + std::strerror(errno));
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return {};
}

Result<void> ReceiveAll(int fd, void* data, std::size_t size) {
  auto* p = static_cast<std::uint8_t*>(data);
  while (size > 0) {
    const ssize_t n = ::recv(fd, p, size, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK))
      return Fail("render worker", kReceiveDeadlinePassed);
    if (n == 0) return Fail("render worker", "the other end closed the connection");
    if (n < 0) return Fail("render worker", std::string("cannot receive: ") + std::strerror(errno));
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return {};
}

}  // namespace

void SentMeshes::Clear() {
  lru_.clear();
  where_.clear();
  bytes_ = 0;
  restart_ = true;
}

std::vector<std::uint8_t> EncodeRenderRequest(const Scene& scene, const Camera& camera,
                                              const RenderSettings& settings, SentMeshes* sent) {
  // The meshes this scene draws, each once.
  std::vector<const robot::TriangleMesh*> used;
  std::unordered_set<std::uint64_t> used_ids;
  for (const DrawItem& item : scene.items)
    if (item.kind == robot::Shape::Kind::kMesh && item.mesh &&
        used_ids.insert(item.mesh->id).second)
      used.push_back(item.mesh.get());

  // What the worker lacks travels; what it holds is drawn most recently now; past the budget,
  // the least recently drawn of the others are dropped.
  bool restart = true;
  std::vector<const robot::TriangleMesh*> send;
  std::vector<std::uint64_t> drop;
  if (sent) {
    restart = sent->restart_;
    sent->restart_ = false;
    for (const robot::TriangleMesh* mesh : used) {
      if (auto it = sent->where_.find(mesh->id); it != sent->where_.end()) {
        sent->lru_.splice(sent->lru_.end(), sent->lru_, it->second);
        continue;
      }
      sent->lru_.push_back({mesh->id, mesh->byte_size()});
      sent->where_[mesh->id] = std::prev(sent->lru_.end());
      sent->bytes_ += mesh->byte_size();
      send.push_back(mesh);
    }
    // This scene's meshes are at the back: stop at the first of them.
    while (sent->bytes_ > sent->budget_ && !sent->lru_.empty() &&
           !used_ids.count(sent->lru_.front().id)) {
      const SentMeshes::Held& victim = sent->lru_.front();
      drop.push_back(victim.id);
      sent->bytes_ -= victim.bytes;
      sent->where_.erase(victim.id);
      sent->lru_.pop_front();
    }
  } else {
    send = used;
  }

  Writer w;
  w.Put(kRequestMagic);
  w.Put(settings);
  PutVector3d(&w, camera.position);
  PutVector3d(&w, camera.target);
  PutVector3d(&w, camera.up);
  w.Put(camera.fov_y_deg);
  PutVector3d(&w, scene.bounds.min());
  PutVector3d(&w, scene.bounds.max());
  w.Put(static_cast<std::uint8_t>(restart));
  w.Put(static_cast<std::uint32_t>(drop.size()));
  for (std::uint64_t id : drop) w.Put(id);
  w.Put(static_cast<std::uint32_t>(send.size()));
  for (const robot::TriangleMesh* mesh : send) PutMesh(&w, *mesh);
  w.Put(static_cast<std::uint32_t>(scene.items.size()));
  for (const DrawItem& item : scene.items) {
    w.Put(static_cast<std::uint8_t>(item.kind));
    w.PutBytes(item.X_WS.data(), sizeof(float) * 16);
    w.PutBytes(item.color.data(), sizeof(float) * 3);
    w.Put(static_cast<std::uint8_t>(item.highlighted | (item.mesh_colors << 1)));
    if (item.kind == robot::Shape::Kind::kMesh)
      w.Put(item.mesh ? item.mesh->id : std::uint64_t{0});  // 0: no mesh, nothing drawn
  }
  w.Put(static_cast<std::uint32_t>(scene.markers.size()));
  for (const Eigen::Vector3f& m : scene.markers) w.PutBytes(m.data(), sizeof(float) * 3);
  return w.Take();
}

Result<RenderRequest> DecodeRenderRequest(std::span<const std::uint8_t> bytes,
                                          ReceivedMeshes* held) {
  Reader r(bytes);
  RenderRequest q;
  std::uint32_t magic = 0;
  if (!r.Get(&magic) || magic != kRequestMagic) return Fail("render request", "is not one");
  Eigen::Vector3d lo, hi;
  if (!r.Get(&q.settings) || !GetVector3d(&r, &q.camera.position) ||
      !GetVector3d(&r, &q.camera.target) || !GetVector3d(&r, &q.camera.up) ||
      !r.Get(&q.camera.fov_y_deg) || !GetVector3d(&r, &lo) || !GetVector3d(&r, &hi))
    return Fail("render request", "ends inside its camera or settings");
  q.scene.bounds = Eigen::AlignedBox3d(lo, hi);

  // The meshes to drop and those brought: applied to `held` only once all of it reads well.
  std::uint8_t restart = 0;
  std::uint32_t drops = 0, brought = 0;
  if (!r.Get(&restart) || !r.Get(&drops) || drops > kMaxMeshes)
    return Fail("render request", "has no mesh counts, or more than 65536 meshes to drop");
  std::unordered_set<std::uint64_t> dropped;
  for (std::uint32_t i = 0; i < drops; ++i) {
    std::uint64_t id = 0;
    if (!r.Get(&id)) return Fail("render request", "ends inside its meshes to drop");
    dropped.insert(id);
  }
  if (!r.Get(&brought) || brought > kMaxMeshes)
    return Fail("render request", "has no mesh count, or more than 65536 meshes");
  std::unordered_map<std::uint64_t, std::shared_ptr<const robot::TriangleMesh>> fresh;
  for (std::uint32_t i = 0; i < brought; ++i) {
    ODORI_ASSIGN_OR_RETURN(mesh, GetMesh(&r));
    fresh[mesh->id] = std::move(mesh);
  }
  auto find = [&](std::uint64_t id) -> std::shared_ptr<const robot::TriangleMesh> {
    if (auto it = fresh.find(id); it != fresh.end()) return it->second;
    if (!held || restart || dropped.count(id)) return nullptr;
    auto it = held->meshes_.find(id);
    return it == held->meshes_.end() ? nullptr : it->second;
  };

  std::uint32_t items = 0;
  if (!r.Get(&items) || items > kMaxItems)
    return Fail("render request", "has no item count, or more than 65536 items");
  q.scene.items.resize(items);
  for (DrawItem& item : q.scene.items) {
    std::uint8_t kind = 0, flags = 0;
    if (!r.Get(&kind) || !r.GetBytes(item.X_WS.data(), sizeof(float) * 16) ||
        !r.GetBytes(item.color.data(), sizeof(float) * 3) || !r.Get(&flags))
      return Fail("render request", "ends inside its items");
    if (kind > static_cast<std::uint8_t>(robot::Shape::Kind::kMesh))
      return Fail("render request", "has an item of unknown kind " + std::to_string(kind));
    item.kind = static_cast<robot::Shape::Kind>(kind);
    item.highlighted = (flags & 1) != 0;
    item.mesh_colors = (flags & 2) != 0;
    if (item.kind != robot::Shape::Kind::kMesh) continue;
    std::uint64_t id = 0;
    if (!r.Get(&id)) return Fail("render request", "ends inside its items");
    if (id == 0) continue;
    item.mesh = find(id);
    if (!item.mesh)
      return Fail("render request", "draws mesh " + std::to_string(id) +
                                        ", which it neither brings nor the worker holds");
  }
  std::uint32_t markers = 0;
  if (!r.Get(&markers) || markers > kMaxItems)
    return Fail("render request", "has no marker count, or more than 65536 markers");
  q.scene.markers.resize(markers);
  for (Eigen::Vector3f& m : q.scene.markers)
    if (!r.GetBytes(m.data(), sizeof(float) * 3))
      return Fail("render request", "ends inside its markers");
  if (!r.done()) return Fail("render request", "has bytes after its markers");

  if (held) {
    if (restart) held->meshes_.clear();
    for (std::uint64_t id : dropped) held->meshes_.erase(id);
    for (auto& [id, mesh] : fresh) held->meshes_[id] = std::move(mesh);
  }
  return q;
}

Result<void> SendFrame(int fd, std::span<const std::uint8_t> bytes) {
  const std::uint64_t size = bytes.size();
  ODORI_TRY(SendAll(fd, &size, sizeof size));
  return SendAll(fd, bytes.data(), bytes.size());
}

Result<std::vector<std::uint8_t>> ReceiveFrame(int fd, std::size_t max_bytes) {
  std::uint64_t size = 0;
  ODORI_TRY(ReceiveAll(fd, &size, sizeof size));
  if (size > max_bytes)
    return Fail("render worker", "a frame of " + std::to_string(size) + " bytes is over the " +
                                     std::to_string(max_bytes) + " allowed");
  std::vector<std::uint8_t> bytes(size);
  ODORI_TRY(ReceiveAll(fd, bytes.data(), bytes.size()));
  return bytes;
}

Result<void> SendRenderReply(int fd, const Result<Image>& image) {
  Writer w;
  w.Put(kReplyMagic);
  w.Put(static_cast<std::uint8_t>(image.ok()));
  if (image.ok()) {
    w.Put(static_cast<std::int32_t>(image->width));
    w.Put(static_cast<std::int32_t>(image->height));
  } else {
    for (const std::string* s : {&image.error().where, &image.error().message}) {
      w.Put(static_cast<std::uint32_t>(s->size()));
      w.PutBytes(s->data(), s->size());
    }
  }
  ODORI_TRY(SendFrame(fd, w.Take()));
  if (image.ok()) ODORI_TRY(SendFrame(fd, image->rgb));
  return {};
}

Result<Image> ReceiveRenderReply(int fd) {
  ODORI_ASSIGN_OR_RETURN(header, ReceiveFrame(fd, kMaxHeaderBytes));
  Reader r(header);
  std::uint32_t magic = 0;
  std::uint8_t ok = 0;
  if (!r.Get(&magic) || magic != kReplyMagic || !r.Get(&ok))
    return Fail("render worker", "answered something that is not a reply");
  if (!ok) {
    Error error;
    for (std::string* s : {&error.where, &error.message}) {
      std::uint32_t size = 0;
      if (!r.Get(&size) || size > kMaxHeaderBytes)
        return Fail("render worker", "sent a broken error");
      s->resize(size);
      if (!r.GetBytes(s->data(), size)) return Fail("render worker", "sent a broken error");
    }
    return error;
  }
  std::int32_t w = 0, h = 0;
  if (!r.Get(&w) || !r.Get(&h) || w <= 0 || h <= 0 || w > 4096 || h > 4096)
    return Fail("render worker", "sent a picture of impossible size");
  Image image;
  image.width = w;
  image.height = h;
  const std::size_t bytes = static_cast<std::size_t>(w) * h * 3;
  ODORI_ASSIGN_OR_RETURN(pixels, ReceiveFrame(fd, bytes));
  if (pixels.size() != bytes) return Fail("render worker", "sent fewer pixels than its size says");
  image.rgb = std::move(pixels);
  return image;
}

}  // namespace odori::renders
