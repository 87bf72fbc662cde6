#include "ui/render/gait_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <QOpenGLBuffer>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLVertexArrayObject>

#ifndef GL_PROGRAM_POINT_SIZE
#define GL_PROGRAM_POINT_SIZE 0x8642
#endif
#ifndef GL_MULTISAMPLE
#define GL_MULTISAMPLE 0x809D
#endif

namespace gs::ui {
namespace {

const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 a_p_visual_m;
layout(location = 1) in vec3 a_n_visual;
uniform mat4 u_X_W_visual;        // rigid: rotation + translation
uniform mat4 u_view_projection;
out vec3 v_p_W;
out vec3 v_n_W;
void main() {
  vec4 p = u_X_W_visual * vec4(a_p_visual_m, 1.0);
  v_p_W = p.xyz;
  v_n_W = mat3(u_X_W_visual) * a_n_visual;
  gl_Position = u_view_projection * p;
}
)";

// Two-sided lighting: the normal is turned towards the eye, so either STL winding works.
const char* kMeshFs = R"(#version 330 core
in vec3 v_p_W;
in vec3 v_n_W;
uniform vec3 u_eye_W;
uniform vec4 u_rgba;
out vec4 o_rgba;
void main() {
  vec3 n = v_n_W;
  if (dot(n, n) < 1e-8) n = cross(dFdx(v_p_W), dFdy(v_p_W));  // no normal in the file: the face's
  n = normalize(n);
  vec3 to_eye = normalize(u_eye_W - v_p_W);
  if (dot(n, to_eye) < 0.0) n = -n;
  const vec3 sky = vec3(0.3, 0.45, 0.84);  // unit, from above front left
  float lambert = 0.28 + 0.42 * max(dot(n, sky), 0.0) + 0.38 * max(dot(n, to_eye), 0.0);
  float specular = 0.18 * pow(max(dot(n, normalize(to_eye + sky)), 0.0), 40.0);
  o_rgba = vec4(min(u_rgba.rgb * lambert + vec3(specular), vec3(1.0)), u_rgba.a);
}
)";

const char* kLineVs = R"(#version 330 core
layout(location = 0) in vec3 a_p_W_m;
layout(location = 1) in vec4 a_rgba;
uniform mat4 u_view_projection;
uniform float u_point_size_px;
out vec4 v_rgba;
void main() {
  v_rgba = a_rgba;
  gl_Position = u_view_projection * vec4(a_p_W_m, 1.0);
  gl_PointSize = u_point_size_px;
}
)";

const char* kLineFs = R"(#version 330 core
in vec4 v_rgba;
uniform bool u_round_points;
out vec4 o_rgba;
void main() {
  if (u_round_points) {
    vec2 c = gl_PointCoord - vec2(0.5);
    if (dot(c, c) > 0.25) discard;
  }
  o_rgba = v_rgba;
}
)";

// Wide lines: glLineWidth > 1 is an error in forward-compatible core contexts (what Qt asks
// for on GLX and macOS), so each segment becomes a screen-space quad here.
const char* kWideLineGs = R"(#version 330 core
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
uniform vec2 u_viewport_px;
uniform float u_line_width_px;
in vec4 v_rgba[];
out vec4 g_rgba;
void main() {
  vec4 a = gl_in[0].gl_Position, b = gl_in[1].gl_Position;
  const float eps = 1e-4;  // clip the segment in front of the eye (w > 0)
  if (a.w < eps && b.w < eps) return;
  if (a.w < eps) a = mix(a, b, (eps - a.w) / (b.w - a.w));
  if (b.w < eps) b = mix(b, a, (eps - b.w) / (a.w - b.w));
  vec2 half_vp = 0.5 * u_viewport_px;
  vec2 d = (b.xy / b.w - a.xy / a.w) * half_vp;
  if (dot(d, d) < 1e-8) d = vec2(1.0, 0.0);
  vec2 n = normalize(vec2(-d.y, d.x)) * (0.5 * u_line_width_px) / half_vp;
  g_rgba = v_rgba[0];
  gl_Position = vec4(a.xy + n * a.w, a.zw); EmitVertex();
  gl_Position = vec4(a.xy - n * a.w, a.zw); EmitVertex();
  g_rgba = v_rgba[1];
  gl_Position = vec4(b.xy + n * b.w, b.zw); EmitVertex();
  gl_Position = vec4(b.xy - n * b.w, b.zw); EmitVertex();
  EndPrimitive();
}
)";

const char* kWideLineFs = R"(#version 330 core
in vec4 g_rgba;
out vec4 o_rgba;
void main() { o_rgba = g_rgba; }
)";

struct LineVertex {
  float p[3];
  float rgba[4];
};

struct Rgba {
  float r, g, b, a;
};

void push(std::vector<LineVertex>& out, const Eigen::Vector3d& p, Rgba c) {
  out.push_back({{float(p.x()), float(p.y()), float(p.z())}, {c.r, c.g, c.b, c.a}});
}

QMatrix4x4 toQ(const Pose& X) {
  QMatrix4x4 m;  // row-major constructor order
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(r, c) = float(X.R_AB(r, c));
    m(r, 3) = float(X.p_AB[r]);
  }
  m(3, 0) = m(3, 1) = m(3, 2) = 0.0f;
  m(3, 3) = 1.0f;
  return m;
}

void buildProgram(QOpenGLShaderProgram& p, const char* vs, const char* fs, const char* name,
                  const char* gs = nullptr) {
  if (!p.addShaderFromSourceCode(QOpenGLShader::Vertex, vs) ||
      (gs && !p.addShaderFromSourceCode(QOpenGLShader::Geometry, gs)) ||
      !p.addShaderFromSourceCode(QOpenGLShader::Fragment, fs) || !p.link()) {
    throw std::runtime_error(std::string("GaitRenderer: the ") + name +
                             " shader program does not build: " + p.log().toStdString());
  }
}

}  // namespace

struct GaitRenderer::Gl {
  QOpenGLContext* context = nullptr;
  QOpenGLShaderProgram mesh_program, line_program, wide_line_program;
  QOpenGLVertexArrayObject mesh_vao, line_vao;
  QOpenGLBuffer mesh_vbo{QOpenGLBuffer::VertexBuffer}, mesh_ibo{QOpenGLBuffer::IndexBuffer};
  QOpenGLBuffer line_vbo{QOpenGLBuffer::VertexBuffer};
  struct Draw {
    std::size_t first_index = 0;
    int index_count = 0;
    QVector4D rgba;
  };
  std::vector<Draw> draws;  ///< per visual
  QString description;
  GLenum first_error = GL_NO_ERROR;
};

GaitRenderer::GaitRenderer() = default;

GaitRenderer::~GaitRenderer() {
  if (gl_ && QOpenGLContext::currentContext() == gl_->context) release();
}

bool GaitRenderer::isInitialized() const {
  return gl_ != nullptr;
}

QString GaitRenderer::glDescription() const {
  return gl_ ? gl_->description : QString();
}

void GaitRenderer::release() {
  if (!gl_) return;
  gl_->mesh_vao.destroy();
  gl_->line_vao.destroy();
  gl_->mesh_vbo.destroy();
  gl_->mesh_ibo.destroy();
  gl_->line_vbo.destroy();
  gl_.reset();  // the programs delete their GL objects with the current context
}

void GaitRenderer::initialize(const std::vector<LinkVisual>& visuals) {
  QOpenGLContext* ctx = QOpenGLContext::currentContext();
  if (!ctx) throw std::runtime_error("GaitRenderer::initialize: no current OpenGL context");
  const QSurfaceFormat f = ctx->format();
  if (ctx->isOpenGLES() || f.version() < qMakePair(3, 3)) {
    throw std::runtime_error("GaitRenderer::initialize: needs OpenGL 3.3 core; the context is " +
                             std::string(ctx->isOpenGLES() ? "OpenGL ES " : "OpenGL ") +
                             std::to_string(f.majorVersion()) + "." +
                             std::to_string(f.minorVersion()));
  }
  release();
  auto gl = std::make_unique<Gl>();
  gl->context = ctx;
  QOpenGLExtraFunctions* fn = ctx->extraFunctions();
  gl->description = QStringLiteral("OpenGL %1, %2")
                        .arg(reinterpret_cast<const char*>(fn->glGetString(GL_VERSION)),
                             reinterpret_cast<const char*>(fn->glGetString(GL_RENDERER)));
  while (fn->glGetError() != GL_NO_ERROR) {
  }

  buildProgram(gl->mesh_program, kMeshVs, kMeshFs, "mesh");
  buildProgram(gl->line_program, kLineVs, kLineFs, "line");
  buildProgram(gl->wide_line_program, kLineVs, kWideLineFs, "wide line", kWideLineGs);

  // One interleaved vertex buffer [p (3), n (3)] and one index buffer for every visual.
  std::vector<float> vertices;
  std::vector<std::uint32_t> indices;
  for (const LinkVisual& v : visuals) {
    const TriangleMesh& m = v.mesh;
    const auto base = static_cast<std::uint32_t>(vertices.size() / 6);
    const bool has_normals = m.normals.size() == m.positions_m.size();
    for (std::size_t i = 0; i < m.positions_m.size(); ++i) {
      const Eigen::Vector3f n = has_normals ? m.normals[i] : Eigen::Vector3f::Zero();
      vertices.insert(vertices.end(), {m.positions_m[i].x(), m.positions_m[i].y(),
                                       m.positions_m[i].z(), n.x(), n.y(), n.z()});
    }
    Gl::Draw d;
    d.first_index = indices.size();
    d.index_count = static_cast<int>(m.indices.size());
    d.rgba = QVector4D(float(v.rgba[0]), float(v.rgba[1]), float(v.rgba[2]), float(v.rgba[3]));
    for (std::uint32_t i : m.indices) indices.push_back(base + i);
    gl->draws.push_back(d);
  }

  gl->mesh_vao.create();
  gl->mesh_vao.bind();
  gl->mesh_vbo.create();
  gl->mesh_vbo.bind();
  gl->mesh_vbo.allocate(vertices.data(), static_cast<int>(vertices.size() * sizeof(float)));
  gl->mesh_ibo.create();
  gl->mesh_ibo.bind();
  gl->mesh_ibo.allocate(indices.data(), static_cast<int>(indices.size() * sizeof(std::uint32_t)));
  fn->glEnableVertexAttribArray(0);
  fn->glEnableVertexAttribArray(1);
  fn->glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  fn->glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                            reinterpret_cast<const void*>(3 * sizeof(float)));
  gl->mesh_vao.release();

  gl->line_vao.create();
  gl->line_vao.bind();
  gl->line_vbo.create();
  gl->line_vbo.setUsagePattern(QOpenGLBuffer::StreamDraw);
  gl->line_vbo.bind();
  fn->glEnableVertexAttribArray(0);
  fn->glEnableVertexAttribArray(1);
  fn->glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), nullptr);
  fn->glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(LineVertex),
                            reinterpret_cast<const void*>(offsetof(LineVertex, rgba)));
  gl->line_vao.release();
  gl->line_vbo.release();
  gl_ = std::move(gl);
}

void GaitRenderer::render(QSize viewport_px, const Camera& camera, const FrameState& frame) {
  if (!gl_) throw std::logic_error("GaitRenderer::render before initialize");
  QOpenGLExtraFunctions* fn = QOpenGLContext::currentContext()->extraFunctions();
  fn->glViewport(0, 0, viewport_px.width(), viewport_px.height());
  const QColor bg = frame.background;
  fn->glClearColor(float(bg.redF()), float(bg.greenF()), float(bg.blueF()), 1.0f);
  fn->glClearDepthf(1.0f);
  fn->glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  fn->glEnable(GL_MULTISAMPLE);
  fn->glEnable(GL_PROGRAM_POINT_SIZE);
  fn->glDisable(GL_CULL_FACE);
  fn->glEnable(GL_DEPTH_TEST);
  fn->glDepthFunc(GL_LEQUAL);
  fn->glDepthMask(GL_TRUE);
  fn->glEnable(GL_BLEND);
  fn->glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);

  const QMatrix4x4 view_projection = camera.projection(viewport_px) * camera.view();
  const Eigen::Vector3d eye = camera.eye_W_m();

  // --- Line geometry of this frame:
  //     [grid | support fill | support outline | stick lines | stick points | ghost lines]
  std::vector<LineVertex> v;
  std::size_t grid_end = 0, fill_end = 0, outline_end = 0, stick_end = 0, points_end = 0,
              ghost_end = 0;
  if (frame.show_grid) {
    Eigen::AlignedBox3d box = frame.ground_extent_W_m;
    if (box.isEmpty())
      box = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 0));
    constexpr double kCell_m = 0.05;
    const double margin = std::max(0.25, 0.5 * box.sizes().head<2>().maxCoeff());
    const int ix0 = int(std::floor((box.min().x() - margin) / kCell_m)),
              ix1 = int(std::ceil((box.max().x() + margin) / kCell_m));
    const int iy0 = int(std::floor((box.min().y() - margin) / kCell_m)),
              iy1 = int(std::ceil((box.max().y() + margin) / kCell_m));
    const Rgba minor{0.55f, 0.58f, 0.63f, 0.35f}, major{0.40f, 0.43f, 0.48f, 0.6f};
    for (int i = ix0; i <= ix1; ++i) {
      const Rgba c = i == 0 ? Rgba{0.55f, 0.60f, 0.25f, 0.9f}
                            : (i % 5 == 0 ? major : minor);  // x = 0: the y axis
      push(v, {i * kCell_m, iy0 * kCell_m, 0.0}, c);
      push(v, {i * kCell_m, iy1 * kCell_m, 0.0}, c);
    }
    for (int j = iy0; j <= iy1; ++j) {
      const Rgba c = j == 0 ? Rgba{0.80f, 0.30f, 0.25f, 0.9f}
                            : (j % 5 == 0 ? major : minor);  // y = 0: the x axis
      push(v, {ix0 * kCell_m, j * kCell_m, 0.0}, c);
      push(v, {ix1 * kCell_m, j * kCell_m, 0.0}, c);
    }
  }
  grid_end = v.size();
  const bool support =
      frame.show_support_polygon && frame.sole_length_m > 0.0 && frame.sole_width_m > 0.0;
  if (support) {
    const Pose& X = frame.pose.X_W_stance_sole;
    const double L = frame.sole_length_m, hw = 0.5 * frame.sole_width_m, lift = 5e-4;
    const Eigen::Vector3d c[4] = {
        X * Eigen::Vector3d(0, -hw, lift), X * Eigen::Vector3d(0, hw, lift),
        X * Eigen::Vector3d(-L, hw, lift), X * Eigen::Vector3d(-L, -hw, lift)};
    const Rgba fill{0.15f, 0.65f, 0.35f, 0.30f}, edge{0.05f, 0.50f, 0.20f, 1.0f};
    for (int i : {0, 1, 2, 0, 2, 3}) push(v, c[i], fill);
    fill_end = v.size();
    for (int i = 0; i < 4; ++i) {
      push(v, c[i], edge);
      push(v, c[(i + 1) % 4], edge);
    }
  } else {
    fill_end = v.size();
  }
  outline_end = v.size();
  if (frame.show_stick_figure) {
    const Rgba bone{0.85f, 0.10f, 0.10f, 1.0f}, trunk{0.60f, 0.05f, 0.55f, 1.0f};
    const auto& P = frame.pose.p_W_chain_m;
    for (std::size_t i = 0; i + 1 < P.size(); ++i) {
      push(v, P[i], bone);
      push(v, P[i + 1], bone);
    }
    if (frame.pose.p_W_trunk_m.size() == 2) {
      push(v, frame.pose.p_W_trunk_m[0], trunk);
      push(v, frame.pose.p_W_trunk_m[1], trunk);
    }
    stick_end = v.size();
    for (const Eigen::Vector3d& p : P) push(v, p, Rgba{0.95f, 0.85f, 0.10f, 1.0f});
    push(v, frame.pose.p_W_com_m, Rgba{0.10f, 0.10f, 0.10f, 1.0f});
    Eigen::Vector3d com_ground = frame.pose.p_W_com_m;
    com_ground.z() = 0.0;
    push(v, com_ground, Rgba{0.10f, 0.10f, 0.10f, 0.6f});
  } else {
    stick_end = v.size();
  }
  points_end = v.size();
  // Footprints of the past steps, the CoM path with its ground projection, the ground force.
  if (frame.sole_length_m > 0.0 && frame.sole_width_m > 0.0) {
    const double L = frame.sole_length_m, hw = 0.5 * frame.sole_width_m, lift = 4e-4;
    const Rgba edge{0.35f, 0.35f, 0.40f, 0.8f};
    for (const Pose& X : frame.footprints_W) {
      const Eigen::Vector3d c[4] = {
          X * Eigen::Vector3d(0, -hw, lift), X * Eigen::Vector3d(0, hw, lift),
          X * Eigen::Vector3d(-L, hw, lift), X * Eigen::Vector3d(-L, -hw, lift)};
      for (int i = 0; i < 4; ++i) {
        push(v, c[i], edge);
        push(v, c[(i + 1) % 4], edge);
      }
    }
  }
  {  // the CoM's ground shadow, on the ground like the footprints (depth tested)
    const Rgba shadow{0.10f, 0.10f, 0.10f, 0.35f};
    const auto& C = frame.com_trail_W_m;
    for (std::size_t i = 0; i + 1 < C.size(); ++i) {
      push(v, {C[i].x(), C[i].y(), 3e-4}, shadow);
      push(v, {C[i + 1].x(), C[i + 1].y(), 3e-4}, shadow);
    }
  }
  const std::size_t footprints_end = v.size();
  {
    const Rgba path{0.10f, 0.10f, 0.10f, 0.85f};
    const auto& C = frame.com_trail_W_m;
    for (std::size_t i = 0; i + 1 < C.size(); ++i) {
      push(v, C[i], path);
      push(v, C[i + 1], path);
    }
  }
  const std::size_t trail_end = v.size();
  if (frame.p_W_cop_m && frame.F_W_N && frame.arrow_m_per_N > 0.0) {
    const Rgba arrow{0.85f, 0.35f, 0.05f, 1.0f};
    const Eigen::Vector3d a = *frame.p_W_cop_m, b = a + frame.arrow_m_per_N * *frame.F_W_N;
    push(v, a, arrow);
    push(v, b, arrow);
    // The head: two strokes back from the tip, in the plane of the arrow and the view.
    const Eigen::Vector3d d = (b - a).normalized();
    Eigen::Vector3d side = d.cross(eye - b);
    if (side.norm() > 1e-9) {
      side.normalize();
      const double h = 0.18 * (b - a).norm();
      for (double sgn : {-1.0, 1.0}) {
        push(v, b, arrow);
        push(v, b - h * d + sgn * 0.5 * h * side, arrow);
      }
    }
  }
  const std::size_t arrow_end = v.size();
  if (frame.ghost && frame.show_stick_figure) {
    const Rgba ghost{0.25f, 0.40f, 0.75f, 0.55f};
    const auto& P = frame.ghost->p_W_chain_m;
    for (std::size_t i = 0; i + 1 < P.size(); ++i) {
      push(v, P[i], ghost);
      push(v, P[i + 1], ghost);
    }
    if (frame.ghost->p_W_trunk_m.size() == 2) {
      push(v, frame.ghost->p_W_trunk_m[0], ghost);
      push(v, frame.ghost->p_W_trunk_m[1], ghost);
    }
  }
  ghost_end = v.size();

  if (!v.empty()) {
    gl_->line_vbo.bind();
    gl_->line_vbo.allocate(v.data(), static_cast<int>(v.size() * sizeof(LineVertex)));
    gl_->line_vbo.release();
  }
  // Lines wider than 1 px go through the geometry shader; the grid stays 1 px native lines.
  auto drawLines = [&](GLenum mode, std::size_t first, std::size_t end, float width_px,
                       float point_px) {
    if (end <= first) return;
    const bool wide = mode == GL_LINES && width_px > 1.0f;
    QOpenGLShaderProgram& lp = wide ? gl_->wide_line_program : gl_->line_program;
    lp.bind();
    lp.setUniformValue("u_view_projection", view_projection);
    lp.setUniformValue("u_point_size_px", point_px);
    if (wide) {
      lp.setUniformValue("u_viewport_px",
                         QVector2D(float(viewport_px.width()), float(viewport_px.height())));
      lp.setUniformValue("u_line_width_px", width_px);
    } else {
      lp.setUniformValue("u_round_points", mode == GL_POINTS);
    }
    gl_->line_vao.bind();
    fn->glDrawArrays(mode, static_cast<GLint>(first), static_cast<GLsizei>(end - first));
    gl_->line_vao.release();
    lp.release();
  };

  // 1. Ground grid: depth tested, not written, so the meshes are never hidden behind a line.
  fn->glDepthMask(GL_FALSE);
  drawLines(GL_LINES, 0, grid_end, 1.0f, 1.0f);
  drawLines(GL_LINES, points_end, footprints_end, 1.5f, 1.0f);  // past footprints, on the ground
  fn->glDepthMask(GL_TRUE);

  // 3. Meshes (opaque) before the translucent support polygon.
  if (frame.show_meshes) {
    QOpenGLShaderProgram& mp = gl_->mesh_program;
    mp.bind();
    mp.setUniformValue("u_view_projection", view_projection);
    mp.setUniformValue("u_eye_W", QVector3D(float(eye.x()), float(eye.y()), float(eye.z())));
    gl_->mesh_vao.bind();
    const std::size_t n = std::min(gl_->draws.size(), frame.pose.X_W_visual.size());
    for (std::size_t i = 0; i < n; ++i) {
      const Gl::Draw& d = gl_->draws[i];
      mp.setUniformValue("u_X_W_visual", toQ(frame.pose.X_W_visual[i]));
      mp.setUniformValue("u_rgba", d.rgba);
      fn->glDrawElements(GL_TRIANGLES, d.index_count, GL_UNSIGNED_INT,
                         reinterpret_cast<const void*>(d.first_index * sizeof(std::uint32_t)));
    }
    // The reference's ghost: the same meshes, translucent and blue-grey, depth tested but
    // not written (the shown robot stays in front where they overlap).
    if (frame.ghost) {
      fn->glDepthMask(GL_FALSE);
      const std::size_t ng = std::min(gl_->draws.size(), frame.ghost->X_W_visual.size());
      for (std::size_t i = 0; i < ng; ++i) {
        const Gl::Draw& d = gl_->draws[i];
        mp.setUniformValue("u_X_W_visual", toQ(frame.ghost->X_W_visual[i]));
        mp.setUniformValue("u_rgba", QVector4D(0.45f, 0.58f, 0.85f, 0.28f));
        fn->glDrawElements(GL_TRIANGLES, d.index_count, GL_UNSIGNED_INT,
                           reinterpret_cast<const void*>(d.first_index * sizeof(std::uint32_t)));
      }
      fn->glDepthMask(GL_TRUE);
    }
    gl_->mesh_vao.release();
    mp.release();
  }

  // 2. Support polygon: translucent fill under the foot, outline on top (the foot hides it).
  fn->glDepthMask(GL_FALSE);
  drawLines(GL_TRIANGLES, grid_end, fill_end, 1.0f, 1.0f);
  fn->glDisable(GL_DEPTH_TEST);
  drawLines(GL_LINES, fill_end, outline_end, 2.0f, 1.0f);

  // The CoM's path with its shadow; the force arrow on top.
  drawLines(GL_LINES, footprints_end, trail_end, 2.0f, 1.0f);
  drawLines(GL_LINES, trail_end, arrow_end, 3.0f, 1.0f);

  // 4. Stick figure on top of everything, the reference's ghost under it.
  drawLines(GL_LINES, arrow_end, ghost_end, 2.5f, 1.0f);
  drawLines(GL_LINES, outline_end, stick_end, 3.0f, 1.0f);
  drawLines(GL_POINTS, stick_end, points_end, 1.0f, 9.0f);
  fn->glDepthMask(GL_TRUE);
  fn->glEnable(GL_DEPTH_TEST);
  for (GLenum e = fn->glGetError(); e != GL_NO_ERROR; e = fn->glGetError()) {
    if (gl_->first_error == GL_NO_ERROR) gl_->first_error = e;
  }
}

unsigned GaitRenderer::firstGlError() const {
  return gl_ ? gl_->first_error : 0u;
}

}  // namespace gs::ui
