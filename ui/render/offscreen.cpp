#include "ui/render/offscreen.hpp"

#include <stdexcept>

#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFramebufferObject>
#include <QOpenGLFunctions>

namespace gs::ui {

QSurfaceFormat gaitSurfaceFormat(int samples) {
  QSurfaceFormat f;
  f.setRenderableType(QSurfaceFormat::OpenGL);
  f.setVersion(3, 3);
  f.setProfile(QSurfaceFormat::CoreProfile);
  f.setDepthBufferSize(24);
  f.setSamples(samples);
  return f;
}

struct OffscreenRenderer::Impl {
  QOpenGLContext context;
  QOffscreenSurface surface;
  std::unique_ptr<QOpenGLFramebufferObject> fbo;
  GaitRenderer renderer;

  void makeCurrent() {
    if (!context.makeCurrent(&surface))
      throw std::runtime_error("OffscreenRenderer: cannot make the context current");
  }
};

OffscreenRenderer::OffscreenRenderer(const std::vector<LinkVisual>& visuals, QSize size_px,
                                     int samples)
    : d_(std::make_unique<Impl>()), size_(size_px) {
  if (size_px.isEmpty()) throw std::invalid_argument("OffscreenRenderer: the image size is empty");
  const QSurfaceFormat format = gaitSurfaceFormat(0);
  d_->context.setFormat(format);
  if (!d_->context.create()) {
    throw std::runtime_error(
        "OffscreenRenderer: cannot create an OpenGL 3.3 core context (is the Qt platform one "
        "with OpenGL, e.g. xcb under xvfb-run, not 'offscreen'?)");
  }
  d_->surface.setFormat(d_->context.format());
  d_->surface.create();
  if (!d_->surface.isValid())
    throw std::runtime_error("OffscreenRenderer: cannot create an offscreen surface");
  d_->makeCurrent();
  QOpenGLFramebufferObjectFormat fbo_format;
  fbo_format.setAttachment(QOpenGLFramebufferObject::CombinedDepthStencil);
  fbo_format.setSamples(samples);
  d_->fbo = std::make_unique<QOpenGLFramebufferObject>(size_px, fbo_format);
  if (!d_->fbo->isValid())
    throw std::runtime_error("OffscreenRenderer: cannot create the framebuffer");
  d_->renderer.initialize(visuals);
}

OffscreenRenderer::~OffscreenRenderer() {
  if (d_->context.makeCurrent(&d_->surface)) {
    d_->renderer.release();
    d_->fbo.reset();
    d_->context.doneCurrent();
  }
}

QString OffscreenRenderer::glDescription() const {
  return d_->renderer.glDescription();
}
unsigned OffscreenRenderer::firstGlError() const {
  return d_->renderer.firstGlError();
}

QImage OffscreenRenderer::render(const Camera& camera, const FrameState& frame) {
  d_->makeCurrent();
  d_->fbo->bind();
  d_->renderer.render(size_, camera, frame);
  d_->context.functions()->glFinish();
  d_->fbo->release();
  // toImage resolves a multisampled framebuffer into a plain one first.
  return d_->fbo->toImage();
}

QImage renderOffscreen(const std::vector<LinkVisual>& visuals, QSize size_px, const Camera& camera,
                       const FrameState& frame, int samples) {
  OffscreenRenderer r(visuals, size_px, samples);
  return r.render(camera, frame);
}

}  // namespace gs::ui
