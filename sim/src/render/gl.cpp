#include "gl.hpp"

#include <fmt/format.h>

#include "mrqp/error.hpp"

namespace mrqp::render {

GlContext::GlContext() : placeholder_(4, 0) {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  context_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (context_ == nullptr) {
    throw Error("OSMesa could not create a GL 3.3 core context (is libosmesa6 Mesa >= 17?)");
  }
  makeCurrent();
}

GlContext::~GlContext() {
  if (context_ != nullptr) OSMesaDestroyContext(context_);
}

void GlContext::makeCurrent() {
  if (OSMesaGetCurrentContext() == context_) return;
  if (!OSMesaMakeCurrent(context_, placeholder_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
    throw Error("OSMesaMakeCurrent failed");
  }
}

void deleteBuffer(GLuint name) {
  glDeleteBuffers(1, &name);
}
void deleteVertexArray(GLuint name) {
  glDeleteVertexArrays(1, &name);
}
void deleteFramebuffer(GLuint name) {
  glDeleteFramebuffers(1, &name);
}
void deleteRenderbuffer(GLuint name) {
  glDeleteRenderbuffers(1, &name);
}
void deleteTexture(GLuint name) {
  glDeleteTextures(1, &name);
}
void deleteProgram(GLuint name) {
  glDeleteProgram(name);
}
void deleteShader(GLuint name) {
  glDeleteShader(name);
}

void checkGl(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) throw Error(fmt::format("GL error 0x{:04x} in {}", e, where));
}

namespace {

GlShader compile(GLenum kind, const char* source) {
  GlShader shader(glCreateShader(kind));
  glShaderSource(shader.get(), 1, &source, nullptr);
  glCompileShader(shader.get());
  GLint ok = 0;
  glGetShaderiv(shader.get(), GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetShaderInfoLog(shader.get(), sizeof log, nullptr, log);
    throw Error(fmt::format("renderer {} shader does not compile: {}",
                            kind == GL_VERTEX_SHADER ? "vertex" : "fragment", log));
  }
  return shader;
}

}  // namespace

GlProgram makeProgram(const char* vertexSource, const char* fragmentSource) {
  const GlShader vs = compile(GL_VERTEX_SHADER, vertexSource);
  const GlShader fs = compile(GL_FRAGMENT_SHADER, fragmentSource);
  GlProgram program(glCreateProgram());
  glAttachShader(program.get(), vs.get());
  glAttachShader(program.get(), fs.get());
  glLinkProgram(program.get());
  GLint ok = 0;
  glGetProgramiv(program.get(), GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetProgramInfoLog(program.get(), sizeof log, nullptr, log);
    throw Error(fmt::format("renderer shader program does not link: {}", log));
  }
  return program;
}

GlMesh::GlMesh(const TriangleMesh& mesh) {
  const auto& vertices = mesh.vertices;
  const auto& indices = mesh.indices;
  static_assert(sizeof(GLuint) == sizeof(std::uint32_t));
  GLuint name = 0;
  glGenVertexArrays(1, &name);
  vao_ = GlVertexArray(name);
  glGenBuffers(1, &name);
  vbo_ = GlBuffer(name);
  glGenBuffers(1, &name);
  ebo_ = GlBuffer(name);
  glBindVertexArray(vao_.get());
  glBindBuffer(GL_ARRAY_BUFFER, vbo_.get());
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
               vertices.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_.get());
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)), indices.data(),
               GL_STATIC_DRAW);
  constexpr GLsizei stride = 6 * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<const void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  count_ = static_cast<GLsizei>(indices.size());
  checkGl("GlMesh upload");
}

void GlMesh::draw() const {
  if (count_ == 0) return;
  glBindVertexArray(vao_.get());
  glDrawElements(GL_TRIANGLES, count_, GL_UNSIGNED_INT, nullptr);
}

}  // namespace mrqp::render
