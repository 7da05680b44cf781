#include "render/shader_program.h"

#include <cstdlib>
#include <filesystem>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "core/io/atomic_file.h"
#include "render/gl.h"

namespace styleerd::render {

namespace {

Result<unsigned> compile(GLenum stage, const std::string& path) {
  Result<std::string> source = read_file_bytes(path);
  if (!source) return Error{source.error()};
  const GLuint shader = glCreateShader(stage);
  const char* text = source->c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
    glGetShaderInfoLog(shader, length, nullptr, log.data());
    glDeleteShader(shader);
    return Error{path + ": compile failed: " + log};
  }
  return shader;
}

}  // namespace

ShaderProgram::~ShaderProgram() {
  if (program_) glDeleteProgram(program_);
}

Status ShaderProgram::load(const std::string& vertex_path, const std::string& fragment_path) {
  Result<unsigned> vs = compile(GL_VERTEX_SHADER, vertex_path);
  if (!vs) return Error{vs.error()};
  Result<unsigned> fs = compile(GL_FRAGMENT_SHADER, fragment_path);
  if (!fs) {
    glDeleteShader(*vs);
    return Error{fs.error()};
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, *vs);
  glAttachShader(program, *fs);
  glLinkProgram(program);
  glDeleteShader(*vs);
  glDeleteShader(*fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
    glGetProgramInfoLog(program, length, nullptr, log.data());
    glDeleteProgram(program);
    return Error{vertex_path + " + " + fragment_path + ": link failed: " + log};
  }
  if (program_) glDeleteProgram(program_);
  program_ = program;
  return Status::Ok();
}

void ShaderProgram::use() const { glUseProgram(program_); }
int ShaderProgram::location(const char* name) const { return glGetUniformLocation(program_, name); }
void ShaderProgram::set(const char* name, int value) const { glUniform1i(location(name), value); }
void ShaderProgram::set(const char* name, float value) const { glUniform1f(location(name), value); }
void ShaderProgram::set(const char* name, const glm::vec3& value) const {
  glUniform3fv(location(name), 1, glm::value_ptr(value));
}
void ShaderProgram::set(const char* name, const glm::vec4& value) const {
  glUniform4fv(location(name), 1, glm::value_ptr(value));
}
void ShaderProgram::set(const char* name, const glm::mat4& value) const {
  glUniformMatrix4fv(location(name), 1, GL_FALSE, glm::value_ptr(value));
}

std::string find_shader_dir(const std::string& executable_path) {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("STYLEERD_SHADER_DIR"); env && *env)
    candidates.emplace_back(env);
  std::error_code ec;
  fs::path dir = fs::weakly_canonical(fs::path(executable_path), ec).parent_path();
  for (int up = 0; up < 4 && !dir.empty(); ++up) {
    candidates.push_back(dir / "shaders");
    dir = dir.parent_path();
  }
  candidates.emplace_back(STYLEERD_SOURCE_SHADER_DIR);
  for (const fs::path& candidate : candidates) {
    if (fs::is_regular_file(candidate / "bones.vert", ec)) return candidate.string();
  }
  return "";
}

}  // namespace styleerd::render
