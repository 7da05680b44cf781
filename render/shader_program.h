// ShaderProgram: a linked GLSL program from one file per stage (shaders/<pass>.vert/.frag).
// Needs a current OpenGL 3.3 core context for every call but the constructor.
#pragma once

#include <string>

#include <glm/glm.hpp>

#include "core/motion/result.h"

namespace styleerd::render {

class ShaderProgram {
 public:
  ShaderProgram() = default;
  ~ShaderProgram();
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  // Compiles and links the two files. Errors name the file and carry the driver's log.
  Status load(const std::string& vertex_path, const std::string& fragment_path);

  unsigned id() const { return program_; }
  void use() const;
  // Uniform locations are looked up by name each time: a handful per draw.
  void set(const char* name, int value) const;
  void set(const char* name, float value) const;
  void set(const char* name, const glm::vec3& value) const;
  void set(const char* name, const glm::vec4& value) const;
  void set(const char* name, const glm::mat4& value) const;
  int location(const char* name) const;

 private:
  unsigned program_ = 0;
};

// The folder holding the shader files: $STYLEERD_SHADER_DIR, else `shaders/` beside the
// executable or up to three folders above it, else the source tree's shaders/ (compiled in).
// Returns "" when none holds bones.vert.
std::string find_shader_dir(const std::string& executable_path);

}  // namespace styleerd::render
