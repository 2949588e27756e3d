#pragma once
// RAII owners of GL objects. Each must be created and destroyed on the thread where its
// context is current (the Renderer guarantees it).
#include <GL/glew.h>

#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

namespace atelier::gl {

// A GL object name with its delete function; movable, not copyable.
template <void (*Delete)(GLuint)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(GLuint id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset() {
    if (id_) Delete(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

void deleteBuffer(GLuint id);
void deleteVertexArray(GLuint id);
void deleteTexture(GLuint id);
void deleteFramebuffer(GLuint id);
void deleteSampler(GLuint id);
void deleteProgram(GLuint id);

using Buffer = Handle<deleteBuffer>;
using VertexArray = Handle<deleteVertexArray>;
using Texture = Handle<deleteTexture>;
using Framebuffer = Handle<deleteFramebuffer>;
using Sampler = Handle<deleteSampler>;

Buffer makeBuffer();
VertexArray makeVertexArray();
Texture makeTexture();
Framebuffer makeFramebuffer();
Sampler makeSampler();

// A 2D texture to render into: storage of `format` (GL_RGBA8, GL_R8, GL_RGBA16F, ...) at
// width x height, linear filtering, clamped to the edge. Left bound to GL_TEXTURE_2D on the
// active unit.
Texture makeRenderTexture(GLenum format, int width, int height);

// A fragment shader file (name as in shaders/) with compile-time switches, each inserted as
// `#define NAME VALUE` after its #version line. Modes are compiled in rather than branched on
// a uniform because llvmpipe executes both sides of every branch, uniform ones included
// (edges.frag at 800x600: 20 ms with a uniform mode switch, 9 ms with a #define).
struct ShaderSource {
  using Defines = std::vector<std::pair<std::string, int>>;
  ShaderSource(const char* f) : file(f) {}  // implicit: a plain file name is a source
  ShaderSource(std::string f) : file(std::move(f)) {}
  ShaderSource(std::string f, Defines d) : file(std::move(f)), defines(std::move(d)) {}
  // "file" or "file[NAME=VALUE,...]": names the variant (program cache key, profiling).
  std::string key() const;

  std::string file;
  Defines defines;
};

// A linked program built from embedded shader files (names as in shaders/).
// Throws Error(kInternal) naming the file and its defines, with the compiler's or linker's
// whole log (on one line), when compiling or linking fails.
class Program {
 public:
  Program() = default;
  Program(std::string_view vertexFile, const ShaderSource& fragment);
  GLuint id() const { return program_.id(); }
  // Location of a uniform, -1 when unused (setting -1 is a no-op in GL). Looked up once per
  // name and kept: llvmpipe's glGetUniformLocation parses the name on every call. With strict
  // uniforms (strictUniforms()), a name that neither shader's source mentions throws
  // Error(kInternal) naming it and the program: a misspelt name would otherwise be ignored.
  GLint uniform(std::string_view name) const;

  // Uniform setters for the currently bound program (see uniform() for unknown names).
  void set(std::string_view name, float v) const { glUniform1f(uniform(name), v); }
  void set(std::string_view name, double v) const {
    glUniform1f(uniform(name), static_cast<float>(v));
  }
  void set(std::string_view name, int v) const { glUniform1i(uniform(name), v); }
  void set(std::string_view name, bool v) const { glUniform1i(uniform(name), v ? 1 : 0); }
  void set(std::string_view name, const glm::vec2& v) const {
    glUniform2f(uniform(name), v.x, v.y);
  }
  void set(std::string_view name, const glm::vec3& v) const {
    glUniform3f(uniform(name), v.x, v.y, v.z);
  }
  void set(std::string_view name, const glm::vec4& v) const {
    glUniform4f(uniform(name), v.x, v.y, v.z, v.w);
  }
  void set(std::string_view name, const glm::mat4& m) const {
    glUniformMatrix4fv(uniform(name), 1, GL_FALSE, &m[0][0]);
  }
  // For uniforms offered to every program of a kind (a pass's size, texel and background):
  // sets `name` when the program uses it, never an error when it does not.
  template <typename T>
  void setIfUsed(std::string_view name, const T& v) const {
    if (location(name) >= 0) set(name, v);
  }
  // A float array uniform `name[...]`, padded with `pad` up to `size` elements.
  void setArray(std::string_view name, const std::vector<double>& v, int size, float pad = 0) const;

 private:
  struct NameHash {
    using is_transparent = void;  // find() by string_view, without a std::string per call
    std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
  };
  GLint location(std::string_view name) const;  // uniform() without the strict check
  Handle<deleteProgram> program_;
  std::string name_;    // "vertex+fragment[defines]", for messages
  std::string source_;  // both shaders' expanded text, kept with strict uniforms only
  mutable std::unordered_map<std::string, GLint, NameHash, std::equal_to<>> locations_;
};

// True in debug builds (no NDEBUG) and where ATELIER_STRICT_UNIFORMS=1 (the GL tests set it):
// a program asked for a uniform its shaders do not mention throws instead of ignoring it. A
// uniform that the shaders declare but the compiler dropped (unused in this variant) is fine.
bool strictUniforms();

// Throws Error(kInternal) naming `where` and the GL error when one is pending;
// GL_OUT_OF_MEMORY becomes Error(kLimitExceeded).
void checkError(const char* where);

}  // namespace atelier::gl
