#pragma once
/// @file
/// Private to the renderer: the OSMesa context and RAII owners of GL objects.

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
// osmesa.h includes GL/gl.h; the GL 2+ entry points are exported by libOSMesa itself.
#include <GL/glext.h>

#include <string>
#include <utility>
#include <vector>

#include "geometry.hpp"

namespace mrqp::render {

/// An OSMesa GL 3.3 core-profile context, current on the calling thread while rendering.
/// Drawing goes to framebuffer objects; the OSMesa buffer itself is a 1×1 placeholder.
class GlContext {
 public:
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Makes the context current on this thread (several renderers may share a thread).
  void makeCurrent();

 private:
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> placeholder_;
};

/// Owns one GL object name and deletes it with `Deleter` (a plain function pointer type).
template <void (*Deleter)(GLuint)>
class GlName {
 public:
  GlName() = default;
  explicit GlName(GLuint name) : name_(name) {}
  ~GlName() { reset(); }
  GlName(GlName&& o) noexcept : name_(std::exchange(o.name_, 0)) {}
  GlName& operator=(GlName&& o) noexcept {
    if (this != &o) {
      reset();
      name_ = std::exchange(o.name_, 0);
    }
    return *this;
  }
  GlName(const GlName&) = delete;
  GlName& operator=(const GlName&) = delete;

  GLuint get() const { return name_; }
  void reset() {
    if (name_ != 0) Deleter(name_);
    name_ = 0;
  }

 private:
  GLuint name_ = 0;
};

void deleteBuffer(GLuint name);
void deleteVertexArray(GLuint name);
void deleteFramebuffer(GLuint name);
void deleteRenderbuffer(GLuint name);
void deleteTexture(GLuint name);
void deleteProgram(GLuint name);
void deleteShader(GLuint name);

using GlBuffer = GlName<deleteBuffer>;
using GlVertexArray = GlName<deleteVertexArray>;
using GlFramebuffer = GlName<deleteFramebuffer>;
using GlRenderbuffer = GlName<deleteRenderbuffer>;
using GlTexture = GlName<deleteTexture>;
using GlProgram = GlName<deleteProgram>;
using GlShader = GlName<deleteShader>;

/// Compiles and links a program; throws Error with the driver's log on failure.
GlProgram makeProgram(const char* vertexSource, const char* fragmentSource);

/// Throws Error naming `where` when GL reports an error (a bug, not bad input).
void checkGl(const char* where);

/// Triangles with per-vertex normals, uploaded once: positions and normals interleaved.
class GlMesh {
 public:
  GlMesh() = default;
  explicit GlMesh(const TriangleMesh& mesh);

  void draw() const;
  bool empty() const { return count_ == 0; }

 private:
  GlVertexArray vao_;
  GlBuffer vbo_, ebo_;
  GLsizei count_ = 0;
};

}  // namespace mrqp::render
