#include "gl_resources.hpp"

#include <cctype>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "atelier/core/embedded_files.hpp"
#include "atelier/core/error.hpp"

namespace atelier::gl {

void deleteBuffer(GLuint id) {
  glDeleteBuffers(1, &id);
}
void deleteVertexArray(GLuint id) {
  glDeleteVertexArrays(1, &id);
}
void deleteTexture(GLuint id) {
  glDeleteTextures(1, &id);
}
void deleteFramebuffer(GLuint id) {
  glDeleteFramebuffers(1, &id);
}
void deleteSampler(GLuint id) {
  glDeleteSamplers(1, &id);
}
void deleteProgram(GLuint id) {
  glDeleteProgram(id);
}

#define ATELIER_GL_MAKE(Type, gen) \
  Type make##Type() {              \
    GLuint id = 0;                 \
    gen(1, &id);                   \
    return Type(id);               \
  }
ATELIER_GL_MAKE(Buffer, glGenBuffers)
ATELIER_GL_MAKE(VertexArray, glGenVertexArrays)
ATELIER_GL_MAKE(Texture, glGenTextures)
ATELIER_GL_MAKE(Framebuffer, glGenFramebuffers)
ATELIER_GL_MAKE(Sampler, glGenSamplers)
#undef ATELIER_GL_MAKE

Texture makeRenderTexture(GLenum format, int width, int height) {
  Texture tex = makeTexture();
  glBindTexture(GL_TEXTURE_2D, tex.id());
  const bool isFloat = format == GL_RGBA16F || format == GL_RGBA32F;
  glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(format), width, height, 0, GL_RGBA,
               isFloat ? GL_FLOAT : GL_UNSIGNED_BYTE, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return tex;
}

namespace {

// A driver's log as one line (errors are one line): its lines joined with " | ".
std::string oneLine(std::string log) {
  while (!log.empty() && (log.back() == '\n' || log.back() == '\0' || log.back() == ' '))
    log.pop_back();
  std::string out;
  for (char c : log) {
    if (c == '\n')
      out += " | ";
    else if (c != '\0' && c != '\r')
      out += c;
  }
  return out;
}

// Source of an embedded shader with its `#include "file"` lines replaced by that file's text
// (GLSL has no includes of its own).
std::string expandIncludes(std::string_view file, int depth = 0) {
  const std::string_view text = shaders::find(file);
  if (text.empty() || depth > 8)
    throw Error(ErrorCode::kInternal, "shader " + std::string(file) + " is not embedded");
  std::string out;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    if (line.rfind("#include \"", 0) == 0 && line.size() > 11 && line.back() == '"')
      out += expandIncludes(line.substr(10, line.size() - 11), depth + 1);
    else
      out += line;
    out += '\n';
    pos = end + 1;
  }
  return out;
}

// Inserts the defines after the first line (GLSL requires #version to come first).
std::string withDefines(std::string source, const ShaderSource::Defines& defines) {
  if (defines.empty()) return source;
  std::string lines;
  for (const auto& [name, value] : defines)
    lines += "#define " + name + " " + std::to_string(value) + "\n";
  const size_t firstLineEnd = source.find('\n');
  source.insert(firstLineEnd == std::string::npos ? source.size() : firstLineEnd + 1, lines);
  return source;
}

GLuint compile(GLenum stage, const ShaderSource& what) {
  const std::string_view file = what.file;
  const ShaderSource::Defines& defines = what.defines;
  const std::string source = withDefines(expandIncludes(file), defines);
  const GLuint shader = glCreateShader(stage);
  const GLchar* text = source.data();
  const GLint length = static_cast<GLint>(source.size());
  glShaderSource(shader, 1, &text, &length);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint size = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &size);
    std::string log(static_cast<size_t>(std::max(size, 1)), '\0');
    glGetShaderInfoLog(shader, size, nullptr, log.data());
    glDeleteShader(shader);
    throw Error(ErrorCode::kInternal, "shader " + what.key() + ": " + oneLine(log));
  }
  return shader;
}

}  // namespace

std::string ShaderSource::key() const {
  if (defines.empty()) return file;
  std::string k = file + "[";
  for (size_t i = 0; i < defines.size(); ++i)
    k += (i ? "," : "") + defines[i].first + "=" + std::to_string(defines[i].second);
  return k + "]";
}

namespace {

// True when `identifier` occurs in `source` as a whole word.
bool mentions(std::string_view source, std::string_view identifier) {
  const auto wordChar = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  };
  for (std::size_t at = source.find(identifier); at != std::string_view::npos;
       at = source.find(identifier, at + 1)) {
    const std::size_t end = at + identifier.size();
    if ((at == 0 || !wordChar(source[at - 1])) && (end == source.size() || !wordChar(source[end])))
      return true;
  }
  return false;
}

}  // namespace

bool strictUniforms() {
#ifndef NDEBUG
  return true;
#else
  static const bool strict = [] {
    const char* v = std::getenv("ATELIER_STRICT_UNIFORMS");
    return v && std::string_view(v) == "1";
  }();
  return strict;
#endif
}

Program::Program(std::string_view vertexFile, const ShaderSource& fragment) {
  name_ = std::string(vertexFile) + "+" + fragment.key();
  if (strictUniforms())
    source_ = expandIncludes(vertexFile) + "\n" +
              withDefines(expandIncludes(fragment.file), fragment.defines);
  const GLuint vs = compile(GL_VERTEX_SHADER, ShaderSource(std::string(vertexFile)));
  GLuint fs = 0;
  try {
    fs = compile(GL_FRAGMENT_SHADER, fragment);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  program_ = Handle<deleteProgram>(glCreateProgram());
  glAttachShader(program_.id(), vs);
  glAttachShader(program_.id(), fs);
  glLinkProgram(program_.id());
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program_.id(), GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint size = 0;
    glGetProgramiv(program_.id(), GL_INFO_LOG_LENGTH, &size);
    std::string log(static_cast<size_t>(std::max(size, 1)), '\0');
    glGetProgramInfoLog(program_.id(), size, nullptr, log.data());
    throw Error(ErrorCode::kInternal, "program " + name_ + ": " + oneLine(log));
  }
}

GLint Program::location(std::string_view name) const {
  const auto known = locations_.find(name);
  if (known != locations_.end()) return known->second;
  const std::string key(name);
  const GLint location = glGetUniformLocation(program_.id(), key.c_str());
  locations_.emplace(key, location);
  return location;
}

GLint Program::uniform(std::string_view name) const {
  const GLint at = location(name);
  // "uBands[0]" and "uLight.colour" are declared as "uBands" and "uLight".
  if (at < 0 && strictUniforms() && !mentions(source_, name.substr(0, name.find_first_of("[."))))
    throw Error(ErrorCode::kInternal, "uniform '" + std::string(name) + "' is not in program " +
                                          name_ + " (a misspelt name?)");
  return at;
}

void Program::setArray(std::string_view name, const std::vector<double>& v, int size,
                       float pad) const {
  std::vector<float> values(static_cast<size_t>(size), pad);
  for (size_t i = 0; i < v.size() && i < values.size(); ++i) values[i] = static_cast<float>(v[i]);
  glUniform1fv(uniform(name), size, values.data());
}

void checkError(const char* where) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return;
  while (glGetError() != GL_NO_ERROR) {
  }
  if (e == GL_OUT_OF_MEMORY)
    throw Error(ErrorCode::kLimitExceeded,
                std::string(where) + ": the GL driver ran out of memory");
  throw Error(
      ErrorCode::kInternal, std::string(where) + ": GL error 0x" + [&] {
        char buf[16];
        std::snprintf(buf, sizeof buf, "%04x", e);
        return std::string(buf);
      }());
}

}  // namespace atelier::gl
