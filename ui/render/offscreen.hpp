#pragma once
// The GaitRenderer into an image, without a window: a QOffscreenSurface, its own OpenGL 3.3
// core context and a (multisampled) QOpenGLFramebufferObject. For tests and screenshots.
// Needs a QGuiApplication; on Linux a platform with OpenGL (xcb, wayland, eglfs — the
// "offscreen" platform has none).

#include <memory>
#include <vector>

#include <QImage>
#include <QSize>
#include <QSurfaceFormat>

#include "ui/render/gait_renderer.hpp"

namespace gs::ui {

/// The surface format the 3D view asks for: OpenGL 3.3 core, 24-bit depth, `samples` MSAA.
QSurfaceFormat gaitSurfaceFormat(int samples = 4);

/// Keeps a context, a renderer with the meshes uploaded and a framebuffer between frames.
class OffscreenRenderer {
 public:
  /// Throws std::runtime_error if no OpenGL 3.3 core context or framebuffer can be made.
  OffscreenRenderer(const std::vector<LinkVisual>& visuals, QSize size_px, int samples = 4);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// One frame, as a QImage::Format_RGB32-compatible image of size_px (y down, as usual).
  QImage render(const Camera& camera, const FrameState& frame);
  QSize size() const { return size_; }
  QString glDescription() const;
  unsigned firstGlError() const;  ///< GaitRenderer::firstGlError

 private:
  struct Impl;
  std::unique_ptr<Impl> d_;
  QSize size_;
};

/// One frame in one call (makes and drops the context).
QImage renderOffscreen(const std::vector<LinkVisual>& visuals, QSize size_px, const Camera& camera,
                       const FrameState& frame, int samples = 4);

}  // namespace gs::ui
