// odori-render-worker: one GL context in a process of its own, drawing the scenes its parent
// (a RenderProcess) sends over the socket it was given, until the parent closes it.
#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>

#include "renders/render_wire.h"
#include "renders/renderer.h"

int main(int argc, char** argv) {
  using namespace odori::renders;
  using odori::Result;
  if (argc != 3 || std::strcmp(argv[1], "--socket-fd") != 0) {
    std::fprintf(stderr,
                 "odori-render-worker draws for odori's render service, which starts it; it is "
                 "not run by hand\n");
    return 2;
  }
  const int fd = std::atoi(argv[2]);
  // Die with the parent, and keep none of its other descriptors. Ctrl-C on a terminal reaches
  // the whole process group: the parent finishes the pictures in flight, then closes the socket.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  std::signal(SIGINT, SIG_IGN);
  if (::getppid() == 1) return 0;
  ::close_range(static_cast<unsigned>(fd) + 1, ~0U, 0);

  auto renderer = Renderer::Create();
  const std::string hello = renderer.ok() ? "" : renderer.error().ToString();
  if (!SendFrame(fd, {reinterpret_cast<const std::uint8_t*>(hello.data()), hello.size()}).ok() ||
      !renderer.ok())
    return 1;
  // A request brings the meshes this worker does not hold yet: the first of a large robot's is
  // large.
  constexpr std::size_t kMaxRequestBytes = std::size_t{1} << 30;
  ReceivedMeshes meshes;
  while (true) {
    auto request = ReceiveFrame(fd, kMaxRequestBytes);
    if (!request.ok()) return 0;  // the parent closed the socket: done
    auto decoded = DecodeRenderRequest(*request, &meshes);
    const Result<Image> image =
        decoded.ok() ? (*renderer)->Render(decoded->scene, decoded->camera, decoded->settings)
                     : Result<Image>(decoded.error());
    if (!SendRenderReply(fd, image).ok()) return 0;
  }
}
