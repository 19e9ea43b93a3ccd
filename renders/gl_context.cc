#include "renders/gl_context.h"

#include <GL/osmesa.h>

#include <vector>

namespace odori::renders {

struct GlContext::Impl {
  OSMesaContext context = nullptr;
  // OSMesa needs a default framebuffer to make a context current; odori draws into its own
  // framebuffer objects, so a tiny one suffices.
  std::vector<unsigned char> buffer = std::vector<unsigned char>(16 * 16 * 4);
};

GlContext::GlContext(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

GlContext::~GlContext() {
  if (impl_ && impl_->context) OSMesaDestroyContext(impl_->context);
}

Result<std::unique_ptr<GlContext>> GlContext::Create() {
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  auto impl = std::make_unique<Impl>();
  impl->context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!impl->context)
    return Fail("OSMesa", "cannot create an OpenGL 3.3 core context (is libosmesa6 installed?)");
  std::unique_ptr<GlContext> context(new GlContext(std::move(impl)));
  context->MakeCurrent();
  return context;
}

void GlContext::MakeCurrent() {
  OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, 16, 16);
}

}  // namespace odori::renders
