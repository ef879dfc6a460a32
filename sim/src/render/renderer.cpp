#include "mrqp/sim/renderer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <map>
#include <numbers>

#include "geometry.hpp"
#include "gl.hpp"
#include "mrqp/error.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/model/data.hpp"
#include "shaders.hpp"

namespace mrqp {
namespace {

using render::GlFramebuffer;
using render::GlMesh;
using render::GlProgram;
using render::GlRenderbuffer;
using render::GlTexture;

constexpr double kGridSpacing = 0.5;
constexpr double kGroundFadeStart = 4.0;  // m from the camera target, then into the background
constexpr double kGroundFadeEnd = 11.0;
constexpr double kOverlayHeight = 0.002;  // support polygon and CoM marker above the ground
const Eigen::Vector4d kSupportColor(0.10, 0.62, 0.30, 1.0);
const Eigen::Vector4d kComColor(0.12, 0.42, 0.95, 1.0);
// For geometry whose model gives no colour: a light blue-grey that reads as a robot shell.
const Eigen::Vector4d kDefaultColor(0.76, 0.78, 0.82, 1.0);

// A mesh file on the GPU, with its vertices kept for exact bounds.
struct GpuMesh {
  struct Part {
    GlMesh mesh;
    Eigen::Vector4d rgba;
    bool hasColor = false;
  };
  std::vector<Part> parts;
  Matrix3Xd points;
};

// A linked program with the locations of the uniforms set per draw.
struct ShaderProgram {
  GlProgram program;
  GLint model = -1, normal = -1, color = -1;

  ShaderProgram() = default;
  ShaderProgram(const char* vertex, const std::string& fragment)
      : program(render::makeProgram(vertex, fragment.c_str())) {
    model = glGetUniformLocation(program.get(), "uModel");
    normal = glGetUniformLocation(program.get(), "uNormalMatrix");
    color = glGetUniformLocation(program.get(), "uColor");
  }
  GLuint get() const { return program.get(); }
};

// Indices into Renderer::Impl::programs.
enum ProgramKind : std::size_t {
  kLit,
  kLitShadowed,
  kGround,
  kGroundShadowed,
  kFlat,
  kDepth,
  kKinds
};

// One thing to draw: a unit primitive or a mesh part under a model matrix.
struct DrawItem {
  const GlMesh* mesh = nullptr;
  Eigen::Matrix4d model = Eigen::Matrix4d::Identity();
  Eigen::Matrix3d normal = Eigen::Matrix3d::Identity();
  Eigen::Vector4d rgba = Eigen::Vector4d::Ones();
  bool cull = true;  // closed primitives; meshes may be open or inconsistently wound
  bool castsShadow = true;
};

Eigen::Matrix4d affine(const Eigen::Matrix3d& linear, const Eigen::Vector3d& translation) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = linear;
  m.topRightCorner<3, 1>() = translation;
  return m;
}

// Right-handed view matrix looking from eye at target (OpenGL convention: -z forward).
Eigen::Matrix4d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& up) {
  const Eigen::Vector3d f = (target - eye).normalized();
  Eigen::Vector3d s = f.cross(up);
  if (s.norm() < 1e-9)
    s = f.cross(std::abs(f.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
  s.normalize();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix3d R;
  R.row(0) = s.transpose();
  R.row(1) = u.transpose();
  R.row(2) = -f.transpose();
  return affine(R, -(R * eye));
}

Eigen::Matrix4d perspective(double fovYDegrees, double aspect, double near, double far) {
  const double f = 1.0 / std::tan(fovYDegrees * std::numbers::pi / 360.0);
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = f / aspect;
  p(1, 1) = f;
  p(2, 2) = (far + near) / (near - far);
  p(2, 3) = 2 * far * near / (near - far);
  p(3, 2) = -1;
  return p;
}

Eigen::Matrix4d orthographic(const Eigen::AlignedBox3d& box) {
  const Eigen::Vector3d lo = box.min(), hi = box.max();
  Eigen::Matrix4d p = Eigen::Matrix4d::Identity();
  // View space looks down -z: depth runs from -hi.z (near) to -lo.z (far).
  p(0, 0) = 2 / (hi.x() - lo.x());
  p(1, 1) = 2 / (hi.y() - lo.y());
  p(2, 2) = -2 / (hi.z() - lo.z());
  p(0, 3) = -(hi.x() + lo.x()) / (hi.x() - lo.x());
  p(1, 3) = -(hi.y() + lo.y()) / (hi.y() - lo.y());
  p(2, 3) = (hi.z() + lo.z()) / (hi.z() - lo.z());
  return p;
}

void extendTransformed(Eigen::AlignedBox3d& box, const Eigen::Matrix4d& m,
                       const Matrix3Xd& points) {
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    box.extend(m.topLeftCorner<3, 3>() * points.col(i) + m.topRightCorner<3, 1>());
  }
}

Matrix3Xd pointsOf(const render::TriangleMesh& mesh) {
  Matrix3Xd points(3, mesh.vertexCount());
  for (Eigen::Index k = 0; k < points.cols(); ++k) {
    const auto v = static_cast<std::size_t>(6 * k);
    points.col(k) = Eigen::Vector3d(mesh.vertices[v], mesh.vertices[v + 1], mesh.vertices[v + 2]);
  }
  return points;
}

// A GPU primitive with its vertices, which bound it exactly under any placement.
struct Primitive {
  explicit Primitive(const render::TriangleMesh& m) : mesh(m), points(pointsOf(m)) {}
  GlMesh mesh;
  Matrix3Xd points;
};

}  // namespace

struct Renderer::Impl {
  // Declared first so that it is destroyed last, after every GL object.
  render::GlContext context;
  RendererOptions options;
  std::array<ShaderProgram, kKinds> programs;
  Primitive box, cylinder, sphere, cone, square;
  std::map<std::string, std::unique_ptr<GpuMesh>> meshes;

  // Offscreen targets, rebuilt when the image size changes.
  int width = 0, height = 0;
  GlFramebuffer drawFbo, resolveFbo, shadowFbo;
  GlRenderbuffer drawColor, drawDepth, resolveColor;
  GlTexture shadowMap;

  // Geometry of one frame, in the world.
  struct Frame {
    std::vector<DrawItem> opaque, transparent, overlays;
    std::vector<DrawItem> comItems;  // drawn again, faintly, where hidden
    Eigen::AlignedBox3d bounds;      // everything but the ground
    Eigen::AlignedBox3d casterBounds;
  };

  explicit Impl(const RendererOptions& o)
      : options(o),
        box(render::makeUnitBox()),
        cylinder(render::makeUnitCylinder(24)),
        sphere(render::makeUnitSphere(24, 12)),
        cone(render::makeUnitCone(24)),
        square(render::makeUnitSquare()) {
    if (options.samples < 1) options.samples = 1;
    const auto lit = [](const char* defines) {
      return std::string("#version 330 core\n") + defines + render::kLitFragmentShader;
    };
    programs[kLit] = ShaderProgram(render::kSceneVertexShader, lit(""));
    programs[kLitShadowed] = ShaderProgram(render::kSceneVertexShader, lit("#define SHADOWS\n"));
    programs[kGround] = ShaderProgram(render::kSceneVertexShader, lit("#define GROUND\n"));
    programs[kGroundShadowed] =
        ShaderProgram(render::kSceneVertexShader, lit("#define GROUND\n#define SHADOWS\n"));
    programs[kFlat] = ShaderProgram(render::kSceneVertexShader, render::kFlatFragmentShader);
    programs[kDepth] = ShaderProgram(render::kSceneVertexShader, render::kDepthFragmentShader);
    if (options.shadows) makeShadowTarget();
    render::checkGl("Renderer setup");
  }

  ~Impl() {
    // GL objects are deleted by their owners below; they need this context current.
    try {
      context.makeCurrent();
    } catch (...) {
    }
  }

  void makeShadowTarget() {
    GLuint name = 0;
    glGenTextures(1, &name);
    shadowMap = GlTexture(name);
    glBindTexture(GL_TEXTURE_2D, shadowMap.get());
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, options.shadowMapSize,
                 options.shadowMapSize, 0, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glGenFramebuffers(1, &name);
    shadowFbo = GlFramebuffer(name);
    glBindFramebuffer(GL_FRAMEBUFFER, shadowFbo.get());
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadowMap.get(), 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw Error("renderer: the shadow-map framebuffer is incomplete");
    }
  }

  void makeTargets(int w, int h) {
    if (w == width && h == height) return;
    GLuint name = 0;
    const auto renderbuffer = [&](GlRenderbuffer& rb, GLenum format, int samples) {
      glGenRenderbuffers(1, &name);
      rb = GlRenderbuffer(name);
      glBindRenderbuffer(GL_RENDERBUFFER, rb.get());
      if (samples > 1) {
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, w, h);
      } else {
        glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
      }
    };
    const auto framebuffer = [&](GlFramebuffer& fb) {
      glGenFramebuffers(1, &name);
      fb = GlFramebuffer(name);
      glBindFramebuffer(GL_FRAMEBUFFER, fb.get());
    };
    framebuffer(drawFbo);
    renderbuffer(drawColor, GL_RGBA8, options.samples);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              drawColor.get());
    // Stencil marks the patch of ground where shadows can fall (see drawGround).
    renderbuffer(drawDepth, GL_DEPTH24_STENCIL8, options.samples);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                              drawDepth.get());
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw Error(fmt::format("renderer: cannot make a {}x{} framebuffer with {} samples", w, h,
                              options.samples));
    }
    if (options.samples > 1) {
      framebuffer(resolveFbo);
      renderbuffer(resolveColor, GL_RGBA8, 1);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                resolveColor.get());
      if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        throw Error(fmt::format("renderer: cannot make a {}x{} resolve framebuffer", w, h));
      }
    }
    width = w;
    height = h;
    render::checkGl("Renderer targets");
  }

  const GpuMesh& mesh(const Geometry& g, const Model& model) {
    const std::string& file = g.meshFile.empty() ? g.meshUri : g.meshFile;
    auto it = meshes.find(file);
    if (it != meshes.end()) return *it->second;
    const render::MeshAsset asset =
        render::loadMeshAsset(file, fmt::format("link '{}' of model '{}'", g.link, model.name()));
    auto gpu = std::make_unique<GpuMesh>();
    Eigen::Index total = 0;
    for (const auto& part : asset.parts) total += part.triangles.vertexCount();
    gpu->points.resize(3, total);
    Eigen::Index k = 0;
    for (const auto& part : asset.parts) {
      gpu->parts.push_back({GlMesh(part.triangles), part.rgba, part.hasColor});
      const Matrix3Xd points = pointsOf(part.triangles);
      gpu->points.middleCols(k, points.cols()) = points;
      k += points.cols();
    }
    return *meshes.emplace(file, std::move(gpu)).first->second;
  }

  static void add(Frame& frame, DrawItem item, const Matrix3Xd& localPoints, bool overlay = false) {
    Eigen::AlignedBox3d b;
    extendTransformed(b, item.model, localPoints);
    frame.bounds.extend(b);
    if (item.castsShadow) frame.casterBounds.extend(b);
    if (overlay) {
      frame.overlays.push_back(std::move(item));
    } else if (item.rgba[3] < 1.0) {
      frame.transparent.push_back(std::move(item));
    } else {
      frame.opaque.push_back(std::move(item));
    }
  }

  // A primitive scaled by `scale` along its own axes then placed by (R, p).
  DrawItem primitive(const Primitive& m, const Eigen::Matrix3d& R, const Eigen::Vector3d& p,
                     const Eigen::Vector3d& scale, const Eigen::Vector4d& rgba) const {
    DrawItem item;
    item.mesh = &m.mesh;
    item.model = affine(R * scale.asDiagonal(), p);
    item.normal = R * scale.cwiseInverse().asDiagonal();
    item.rgba = rgba;
    return item;
  }

  void addEntity(Frame& frame, const DrawnEntity& entity, std::size_t index) {
    if (!entity.model) throw Error(fmt::format("scene entity {} has no model", index));
    const Model& model = *entity.model;
    if (entity.q.size() != model.nq()) {
      throw Error(fmt::format("scene entity {} ('{}'): q has size {}, the model needs nq = {}",
                              index, model.name(), entity.q.size(), model.nq()));
    }
    Data data(model);
    forwardKinematics(model, data, entity.q);
    updateFramePlacements(model, data);
    for (const Geometry& g : model.visuals()) {
      const SE3 placement = data.framePlacement(g.frame) * g.origin;
      const Eigen::Matrix3d& R = placement.rotation();
      const Eigen::Vector3d& p = placement.translation();
      const Eigen::Vector4d rgba = entity.tint ? *entity.tint : g.hasColor ? g.rgba : kDefaultColor;
      switch (g.shape) {
        case Geometry::Shape::Box:
          add(frame, primitive(box, R, p, g.size, rgba), box.points);
          break;
        case Geometry::Shape::Cylinder:
          add(frame, primitive(cylinder, R, p, Eigen::Vector3d(g.radius, g.radius, g.length), rgba),
              cylinder.points);
          break;
        case Geometry::Shape::Sphere:
          add(frame, primitive(sphere, R, p, Eigen::Vector3d::Constant(g.radius), rgba),
              sphere.points);
          break;
        case Geometry::Shape::Mesh: {
          const GpuMesh& m = mesh(g, model);
          for (const auto& part : m.parts) {
            DrawItem item;
            item.mesh = &part.mesh;
            item.model = affine(R * g.scale.asDiagonal(), p);
            item.normal = R * g.scale.cwiseInverse().asDiagonal();
            item.rgba = rgba;
            if (!entity.tint && !g.hasColor && part.hasColor) item.rgba = part.rgba;
            item.cull = false;
            // The whole file's points bound each part: loose, but only for shadows and framing.
            add(frame, std::move(item), m.points);
          }
          break;
        }
      }
    }
  }

  void addArrow(Frame& frame, const SceneArrow& arrow) {
    const double length = arrow.vector.norm();
    if (!(length > 1e-6)) return;
    const Eigen::Vector3d dir = arrow.vector / length;
    const Eigen::Matrix3d R =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), dir).toRotationMatrix();
    const double head = std::min(0.35 * length, 0.07);
    const double shaft = length - head;
    add(frame,
        primitive(cylinder, R, arrow.origin + 0.5 * shaft * dir,
                  Eigen::Vector3d(0.009, 0.009, shaft), arrow.rgba),
        cylinder.points);
    add(frame,
        primitive(cone, R, arrow.origin + shaft * dir, Eigen::Vector3d(0.022, 0.022, head),
                  arrow.rgba),
        cone.points);
  }

  void addSegment(Frame& frame, const SceneSegment& seg) {
    const Eigen::Vector3d d = seg.b - seg.a;
    const double length = d.norm();
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    for (const Eigen::Vector3d& end : {seg.a, seg.b})
      add(frame, primitive(sphere, I, end, Eigen::Vector3d::Constant(1.3 * seg.radius), seg.rgba),
          sphere.points);
    if (!(length > 1e-6)) return;
    const Eigen::Matrix3d R =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d / length).toRotationMatrix();
    add(frame,
        primitive(cylinder, R, 0.5 * (seg.a + seg.b),
                  Eigen::Vector3d(seg.radius, seg.radius, length), seg.rgba),
        cylinder.points);
  }

  void addCom(Frame& frame, const Eigen::Vector3d& com) {
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    DrawItem ball = primitive(sphere, I, com, Eigen::Vector3d::Constant(0.028), kComColor);
    ball.castsShadow = false;
    frame.comItems.push_back(ball);
    add(frame, ball, sphere.points);
    if (com.z() > kOverlayHeight) {
      DrawItem line = primitive(cylinder, I, Eigen::Vector3d(com.x(), com.y(), 0.5 * com.z()),
                                Eigen::Vector3d(0.0035, 0.0035, com.z()), kComColor);
      line.castsShadow = false;
      frame.comItems.push_back(line);
      add(frame, line, cylinder.points);
    }
    DrawItem marker = primitive(cylinder, I, Eigen::Vector3d(com.x(), com.y(), kOverlayHeight),
                                Eigen::Vector3d(0.022, 0.022, 0.002), kComColor);
    marker.castsShadow = false;
    add(frame, marker, cylinder.points);
  }

  // A ribbon along the closed polygon, and a faint fill (fan: the polygon is convex).
  void addSupportPolygon(Frame& frame, std::deque<GlMesh>& scratch,
                         const std::vector<Eigen::Vector3d>& polygon) {
    if (polygon.size() < 2) return;
    render::TriangleMesh ribbon, fill;
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    const double halfWidth = 0.006;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      Eigen::Vector3d a = polygon[i], b = polygon[(i + 1) % polygon.size()];
      a.z() = b.z() = kOverlayHeight;
      const Eigen::Vector3d along = b - a;
      if (along.norm() < 1e-9) continue;
      const Eigen::Vector3d t = along.normalized() * halfWidth;
      const Eigen::Vector3d side = up.cross(t);
      const auto base = ribbon.vertexCount();
      ribbon.addVertex(a - t - side, up);
      ribbon.addVertex(b + t - side, up);
      ribbon.addVertex(b + t + side, up);
      ribbon.addVertex(a - t + side, up);
      ribbon.indices.insert(ribbon.indices.end(),
                            {base, base + 1, base + 2, base, base + 2, base + 3});
      fill.addVertex(a, up);
    }
    for (std::uint32_t i = 1; i + 1 < fill.vertexCount(); ++i) {
      fill.indices.insert(fill.indices.end(), {0, i, i + 1});
    }
    Matrix3Xd points(3, static_cast<Eigen::Index>(polygon.size()));
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      points.col(static_cast<Eigen::Index>(i)) = polygon[i];
    }
    const auto overlay = [&](const render::TriangleMesh& tri, const Eigen::Vector4d& rgba) {
      if (tri.indices.empty()) return;
      scratch.emplace_back(tri);
      DrawItem item;
      item.mesh = &scratch.back();
      item.rgba = rgba;
      item.cull = false;
      item.castsShadow = false;
      add(frame, item, points, true);
    };
    overlay(fill, Eigen::Vector4d(kSupportColor[0], kSupportColor[1], kSupportColor[2], 0.16));
    overlay(ribbon, kSupportColor);
  }

  void collect(const Scene& scene, Frame& frame, std::deque<GlMesh>& scratch) {
    for (std::size_t i = 0; i < scene.entities.size(); ++i) addEntity(frame, scene.entities[i], i);
    for (const auto& arrow : scene.arrows) addArrow(frame, arrow);
    for (const auto& segment : scene.segments) addSegment(frame, segment);
    if (scene.com) addCom(frame, *scene.com);
    addSupportPolygon(frame, scratch, scene.supportPolygon);
  }

  void setMatrix(GLuint program, const char* name, const Eigen::Matrix4d& m) {
    const Eigen::Matrix4f f = m.cast<float>();
    glUniformMatrix4fv(glGetUniformLocation(program, name), 1, GL_FALSE, f.data());
  }
  void setVector(GLuint program, const char* name, const Eigen::Vector3d& v) {
    glUniform3f(glGetUniformLocation(program, name), static_cast<float>(v.x()),
                static_cast<float>(v.y()), static_cast<float>(v.z()));
  }
  void setVector(GLuint program, const char* name, const Eigen::Vector4d& v) {
    glUniform4f(glGetUniformLocation(program, name), static_cast<float>(v[0]),
                static_cast<float>(v[1]), static_cast<float>(v[2]), static_cast<float>(v[3]));
  }

  // Draws with the program in use (`p`).
  static void draw(const ShaderProgram& p, const DrawItem& item) {
    const Eigen::Matrix4f m = item.model.cast<float>();
    glUniformMatrix4fv(p.model, 1, GL_FALSE, m.data());
    const Eigen::Matrix3f n = item.normal.cast<float>();
    glUniformMatrix3fv(p.normal, 1, GL_FALSE, n.data());
    const Eigen::Vector4f c = item.rgba.cast<float>();
    glUniform4fv(p.color, 1, c.data());
    if (item.cull) {
      glEnable(GL_CULL_FACE);
    } else {
      glDisable(GL_CULL_FACE);
    }
    item.mesh->draw();
  }

  // Orthographic light view fitted around the shadow casters.
  Eigen::Matrix4d lightViewProjection(const Frame& frame, const Eigen::Vector3d& key) const {
    const Eigen::Vector3d centre = frame.casterBounds.center();
    const double radius = std::max(frame.casterBounds.diagonal().norm() * 0.5, 0.05);
    const Eigen::Matrix4d view =
        lookAt(centre + key * (2 * radius), centre, Eigen::Vector3d::UnitZ());
    Eigen::AlignedBox3d lightBox;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d c =
          frame.casterBounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i));
      lightBox.extend(view.topLeftCorner<3, 3>() * c + view.topRightCorner<3, 1>());
    }
    // A little room so that the filter kernel never reads past the casters' edge.
    const Eigen::Vector3d pad = Eigen::Vector3d::Constant(0.05 * radius + 0.02);
    lightBox.extend(lightBox.min() - pad);
    lightBox.extend(lightBox.max() + pad);
    return orthographic(lightBox) * view;
  }

  // The ground plane, pushed back in depth so that soles resting on z = 0 win over it.
  // Sampling the shadow map costs more than the rest of a ground pixel, so only the patch
  // where the casters' shadows can land uses the shadowed program; the stencil keeps the
  // unshadowed pass off that patch (two coplanar passes would z-fight).
  void drawGround(const Frame& frame, const Eigen::Vector3d& target, const Eigen::Vector3d& key,
                  bool shadows) {
    const auto quad = [&](const Eigen::Vector2d& centre, const Eigen::Vector2d& size) {
      DrawItem item;
      item.mesh = &square.mesh;
      item.model = affine(Eigen::Vector3d(size.x(), size.y(), 1).asDiagonal(),
                          Eigen::Vector3d(centre.x(), centre.y(), 0));
      item.rgba = Eigen::Vector4d(0.86, 0.87, 0.89, 1.0);
      item.cull = false;
      return item;
    };
    const double side = 2 * (kGroundFadeEnd + 1);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 4.0f);
    if (shadows && key.z() > 0.05) {
      Eigen::AlignedBox2d patch;
      for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3d c =
            frame.casterBounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i));
        patch.extend(c.head<2>());
        // Where the corner's shadow lands on z = 0, following the light.
        patch.extend((c - key * (c.z() / key.z())).head<2>());
      }
      patch.extend(patch.min() - Eigen::Vector2d::Constant(0.05));
      patch.extend(patch.max() + Eigen::Vector2d::Constant(0.05));
      glEnable(GL_STENCIL_TEST);
      glStencilFunc(GL_ALWAYS, 1, 0xff);
      glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
      const ShaderProgram& shadowed = programs[kGroundShadowed];
      glUseProgram(shadowed.get());
      draw(shadowed, quad(patch.center(), patch.sizes()));
      glStencilFunc(GL_EQUAL, 0, 0xff);
      glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    }
    const ShaderProgram& plain = programs[kGround];
    glUseProgram(plain.get());
    draw(plain, quad(target.head<2>(), Eigen::Vector2d(side, side)));
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_POLYGON_OFFSET_FILL);
  }

  // Where the lights are: they follow the camera, the key from its upper left and slightly
  // in front of the scene, so the lit faces are the ones seen and shadows fall back and to
  // the right; the fill from the right, low.
  struct Lights {
    Eigen::Vector3d key, fill;
  };
  static Lights lightsFor(const Camera& camera) {
    Eigen::Vector3d back = camera.eye - camera.target;
    back.z() = 0;
    back = back.norm() > 1e-9 ? back.normalized() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d right = Eigen::Vector3d::UnitZ().cross(back);
    return {(-0.37 * right + 0.52 * back + Eigen::Vector3d(0, 0, 0.77)).normalized(),
            (0.8 * right + 0.45 * back + Eigen::Vector3d(0, 0, 0.2)).normalized()};
  }

  // Shadow pass: the casters' depth seen from the key light into the shadow map. Returns the
  // light's view-projection, which the lit programs sample the map with.
  Eigen::Matrix4d drawShadowMap(const Frame& frame, const Eigen::Vector3d& key) {
    const Eigen::Matrix4d light = lightViewProjection(frame, key);
    const ShaderProgram& depth = programs[kDepth];
    glUseProgram(depth.get());
    glBindFramebuffer(GL_FRAMEBUFFER, shadowFbo.get());
    glViewport(0, 0, options.shadowMapSize, options.shadowMapSize);
    glClear(GL_DEPTH_BUFFER_BIT);
    setMatrix(depth.get(), "uViewProjection", light);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.5f, 3.0f);
    for (const auto* list : {&frame.opaque, &frame.transparent}) {
      for (DrawItem item : *list) {
        if (!item.castsShadow) continue;
        // Thin open meshes must cast from both sides; closed primitives too, cheaply.
        item.cull = false;
        draw(depth, item);
      }
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
    return light;
  }

  // The colour target, cleared to the background (stencil 0: no shadowed ground yet).
  void beginColorPass(const Camera& camera, const Eigen::Vector4d& bg) {
    glBindFramebuffer(GL_FRAMEBUFFER, drawFbo.get());
    glViewport(0, 0, camera.width, camera.height);
    glClearColor(static_cast<float>(bg[0]), static_cast<float>(bg[1]), static_cast<float>(bg[2]),
                 static_cast<float>(bg[3]));
    glClearStencil(0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  }

  // The camera's view-projection, its far plane beyond the faded ground and the scene.
  static Eigen::Matrix4d viewProjectionOf(const Frame& frame, const Camera& camera) {
    const double distance = (camera.eye - camera.target).norm();
    const double sceneSize = frame.bounds.isEmpty() ? 0.0 : frame.bounds.diagonal().norm();
    const double far = distance + kGroundFadeEnd + 2 * sceneSize + 10;
    const double near = std::clamp(distance * 0.01, 0.005, 0.05);
    return perspective(camera.fovYDegrees, static_cast<double>(camera.width) / camera.height, near,
                       far) *
           lookAt(camera.eye, camera.target, camera.up);
  }

  // The uniforms every colour program shares (all but the depth program), and the shadow
  // map bound to unit 0 (or nothing, without shadows).
  void setColorUniforms(const Frame& frame, const Camera& camera, const Lights& lights,
                        const Eigen::Matrix4d& light, const Eigen::Vector4d& bg, bool shadows) {
    const Eigen::Matrix4d viewProjection = viewProjectionOf(frame, camera);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, shadows ? shadowMap.get() : 0);
    for (std::size_t k = 0; k < kDepth; ++k) {
      const GLuint program = programs[k].get();
      glUseProgram(program);
      setMatrix(program, "uViewProjection", viewProjection);
      setMatrix(program, "uLightViewProjection", light);
      setVector(program, "uEye", camera.eye);
      setVector(program, "uKeyDirection", lights.key);
      setVector(program, "uFillDirection", lights.fill);
      setVector(program, "uBackground", bg);
      glUniform2f(glGetUniformLocation(program, "uGroundCentre"),
                  static_cast<float>(camera.target.x()), static_cast<float>(camera.target.y()));
      glUniform2f(glGetUniformLocation(program, "uGroundFade"),
                  static_cast<float>(kGroundFadeStart), static_cast<float>(kGroundFadeEnd));
      glUniform1f(glGetUniformLocation(program, "uGridSpacing"), static_cast<float>(kGridSpacing));
      glUniform1f(glGetUniformLocation(program, "uShadowTexel"),
                  1.0f / static_cast<float>(options.shadowMapSize));
      glUniform1i(glGetUniformLocation(program, "uShadowMap"), 0);
    }
  }

  // Overlays on the ground (support polygon, CoM marker), flat, pulled toward the camera so
  // that they win over the ground they lie on. Blending is on.
  void drawOverlays(const Frame& frame) {
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(-1.0f, -4.0f);
    glUseProgram(programs[kFlat].get());
    for (const auto& item : frame.overlays) draw(programs[kFlat], item);
    glDisable(GL_POLYGON_OFFSET_FILL);
  }

  // Transparent items, back to front by centre distance; a stable sort keeps equal
  // distances in scene order. Blending is on.
  void drawTransparent(Frame& frame, const ShaderProgram& lit, const Eigen::Vector3d& eye) {
    std::stable_sort(frame.transparent.begin(), frame.transparent.end(),
                     [&](const DrawItem& a, const DrawItem& b) {
                       return (a.model.topRightCorner<3, 1>() - eye).squaredNorm() >
                              (b.model.topRightCorner<3, 1>() - eye).squaredNorm();
                     });
    glUseProgram(lit.get());
    for (const auto& item : frame.transparent) draw(lit, item);
  }

  // The CoM is usually inside the robot: show the hidden part faintly through it. Blending
  // is on.
  static void drawHiddenCom(const Frame& frame, const ShaderProgram& lit) {
    glDepthFunc(GL_GREATER);
    for (DrawItem item : frame.comItems) {
      item.rgba[3] = 0.45;
      draw(lit, item);
    }
    glDepthFunc(GL_LESS);
  }

  // The rendered pixels (resolved when multisampled), top row first.
  Image readImage(const Camera& camera) {
    GLuint readFbo = drawFbo.get();
    if (options.samples > 1) {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, drawFbo.get());
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolveFbo.get());
      glBlitFramebuffer(0, 0, camera.width, camera.height, 0, 0, camera.width, camera.height,
                        GL_COLOR_BUFFER_BIT, GL_NEAREST);
      readFbo = resolveFbo.get();
    }
    Image image;
    image.width = camera.width;
    image.height = camera.height;
    const std::size_t row = static_cast<std::size_t>(camera.width) * 4;
    std::vector<std::uint8_t> bottomUp(row * static_cast<std::size_t>(camera.height));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, readFbo);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, camera.width, camera.height, GL_RGBA, GL_UNSIGNED_BYTE, bottomUp.data());
    render::checkGl("Renderer::render");
    // GL's rows start at the bottom; Image's at the top.
    image.rgba.resize(bottomUp.size());
    for (int y = 0; y < camera.height; ++y) {
      std::copy_n(
          bottomUp.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y)), row,
          image.rgba.begin() +
              static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(camera.height - 1 - y)));
    }
    return image;
  }

  // One image: the shadow pass, then opaque items, the ground, and the blended passes.
  Image render(const Scene& scene, const Camera& camera) {
    if (camera.width <= 0 || camera.height <= 0) {
      throw Error(
          fmt::format("renderer: image size {}x{} is not positive", camera.width, camera.height));
    }
    context.makeCurrent();
    Frame frame;
    std::deque<GlMesh> scratch;  // stable addresses for the draw items
    collect(scene, frame, scratch);
    makeTargets(camera.width, camera.height);
    const Lights lights = lightsFor(camera);

    const bool shadows = options.shadows && !frame.casterBounds.isEmpty();
    Eigen::Matrix4d light = Eigen::Matrix4d::Identity();
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_BLEND);
    glFrontFace(GL_CCW);
    glCullFace(GL_BACK);
    if (shadows) light = drawShadowMap(frame, lights.key);

    beginColorPass(camera, scene.background);
    setColorUniforms(frame, camera, lights, light, scene.background, shadows);
    const ShaderProgram& lit = programs[shadows ? kLitShadowed : kLit];
    glUseProgram(lit.get());
    for (const auto& item : frame.opaque) draw(lit, item);
    if (scene.grid) drawGround(frame, camera.target, lights.key, shadows);

    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    drawOverlays(frame);
    drawTransparent(frame, lit, camera.eye);
    drawHiddenCom(frame, lit);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    return readImage(camera);
  }
};

Renderer::Renderer() : Renderer(RendererOptions{}) {}
Renderer::Renderer(const RendererOptions& options) : impl_(std::make_unique<Impl>(options)) {}
Renderer::~Renderer() = default;

Image Renderer::render(const Scene& scene, const Camera& camera) {
  return impl_->render(scene, camera);
}

Eigen::AlignedBox3d Renderer::bounds(const Scene& scene) {
  impl_->context.makeCurrent();
  Impl::Frame frame;
  std::deque<GlMesh> scratch;
  impl_->collect(scene, frame, scratch);
  return frame.bounds;
}

Eigen::VectorXd Renderer::placeOnGround(const std::shared_ptr<const Model>& model,
                                        const Eigen::VectorXd& q) {
  if (!model || !model->hasFloatingBase()) {
    throw ModelError(fmt::format("placeOnGround: model '{}' has no floating base to move",
                                 model ? model->name() : std::string("(null)")));
  }
  Scene scene;
  scene.entities.push_back({model, q, std::nullopt});
  const Eigen::AlignedBox3d box = bounds(scene);
  if (box.isEmpty()) {
    throw ModelError(
        fmt::format("placeOnGround: model '{}' has no visual geometry", model->name()));
  }
  Eigen::VectorXd out = q;
  out[2] -= box.min().z();
  return out;
}

std::size_t Renderer::cachedMeshCount() const {
  return impl_->meshes.size();
}

Camera frameCamera(const Eigen::AlignedBox3d& box, double azimuthDegrees, double elevationDegrees,
                   int width, int height, double fovYDegrees, double margin) {
  Camera camera;
  camera.width = width;
  camera.height = height;
  camera.fovYDegrees = fovYDegrees;
  const Eigen::AlignedBox3d b = box.isEmpty() ? Eigen::AlignedBox3d(Eigen::Vector3d(-0.5, -0.5, 0),
                                                                    Eigen::Vector3d(0.5, 0.5, 1))
                                              : box;
  const double az = azimuthDegrees * std::numbers::pi / 180;
  const double el = elevationDegrees * std::numbers::pi / 180;
  const Eigen::Vector3d back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                             std::sin(el));
  camera.target = b.center();
  const Eigen::Matrix4d view = lookAt(camera.target + back, camera.target, camera.up);
  const double tanY = std::tan(fovYDegrees * std::numbers::pi / 360);
  const double tanX = tanY * width / std::max(height, 1);
  // Each corner, in a view placed at unit distance, fixes how far back the eye must be.
  double distance = 0;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d c = b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i));
    const Eigen::Vector3d v = view.topLeftCorner<3, 3>() * c + view.topRightCorner<3, 1>();
    // v.z is -1 at the target; a corner nearer the eye by dz needs dz more distance.
    const double dz = v.z() + 1;
    distance = std::max(
        {distance, dz + margin * std::abs(v.x()) / tanX, dz + margin * std::abs(v.y()) / tanY});
  }
  camera.eye = camera.target + back * std::max(distance, 0.1);
  return camera;
}

}  // namespace mrqp
