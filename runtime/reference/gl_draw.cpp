// Draws a ReferenceScene through GL. Everything here works with any current
// context; osmesa_driver.cpp only makes one.
#include "runtime/reference/gl_draw.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <set>
#include <utility>

#include <glm/glm.hpp>

#include "runtime/threejs/frustum.h"
#include "runtime/threejs/uniforms.h"

namespace glint {

namespace {

// Owns the GL objects of one draw, so that an exception part-way deletes them.
class GlObjects {
 public:
  explicit GlObjects(const GlFunctions& gl) : gl_(gl) {}
  GlObjects(const GlObjects&) = delete;
  GlObjects& operator=(const GlObjects&) = delete;
  ~GlObjects() {
    for (GLuint program : programs_) gl_.DeleteProgram(program);
    for (GLuint shader : shaders_) gl_.DeleteShader(shader);
    if (!vertex_arrays_.empty()) gl_.DeleteVertexArrays(static_cast<GLsizei>(vertex_arrays_.size()), vertex_arrays_.data());
    if (!buffers_.empty()) gl_.DeleteBuffers(static_cast<GLsizei>(buffers_.size()), buffers_.data());
    if (!queries_.empty()) gl_.DeleteQueries(static_cast<GLsizei>(queries_.size()), queries_.data());
  }

  GLuint buffer() { return generate(gl_.GenBuffers, buffers_); }
  GLuint vertex_array() { return generate(gl_.GenVertexArrays, vertex_arrays_); }
  GLuint query() { return generate(gl_.GenQueries, queries_); }
  GLuint shader(GLenum kind) {
    shaders_.push_back(gl_.CreateShader(kind));
    return shaders_.back();
  }
  GLuint program() {
    programs_.push_back(gl_.CreateProgram());
    return programs_.back();
  }

 private:
  template <typename Generator>
  GLuint generate(Generator generator, std::vector<GLuint>& owned) {
    GLuint id = 0;
    generator(1, &id);
    owned.push_back(id);
    return id;
  }

  const GlFunctions& gl_;
  std::vector<GLuint> buffers_, vertex_arrays_, queries_, shaders_, programs_;
};

// A mesh compiled, linked and uploaded, ready to draw.
struct PreparedMesh {
  const ReferenceMesh* source = nullptr;
  size_t index = 0;  // in ReferenceScene::meshes
  GLuint program = 0;
  GLuint vertex_array = 0;
  std::vector<GLuint> constant_locations;  // active attributes the geometry lacks
  bool captures = false;                   // linked with transform feedback varyings
  VertexOutputTable outputs;          // layout set at link, values at capture
};

std::string mesh_label(const ReferenceMesh& mesh, size_t index) {
  if (mesh.mesh != nullptr && !mesh.mesh->name.empty()) return "mesh '" + mesh.mesh->name + "'";
  return "mesh #" + std::to_string(index);
}

// The first non-blank line of an info log, for a one-line message.
std::string first_log_line(const std::string& log) {
  size_t start = 0;
  while (start < log.size()) {
    size_t end = log.find('\n', start);
    if (end == std::string::npos) end = log.size();
    std::string line = log.substr(start, end - start);
    if (line.find_first_not_of(" \t\r") != std::string::npos) {
      while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
      return line;
    }
    start = end + 1;
  }
  return "(GL gave no log)";
}

std::string shader_log(const GlFunctions& gl, GLuint shader) {
  GLint length = 0;
  gl.GetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
  gl.GetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
  log.resize(std::string(log.c_str()).size());
  return log;
}

std::string program_log(const GlFunctions& gl, GLuint program) {
  GLint length = 0;
  gl.GetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
  gl.GetProgramInfoLog(program, static_cast<GLsizei>(log.size()), nullptr, log.data());
  log.resize(std::string(log.c_str()).size());
  return log;
}

GLuint compile_shader(const GlFunctions& gl, GlObjects& objects, GLenum kind, const std::string& source,
                      const std::string& label) {
  GLuint shader = objects.shader(kind);
  std::string text = versioned_source(source);
  const GLchar* pointer = text.c_str();
  GLint length = static_cast<GLint>(text.size());
  gl.ShaderSource(shader, 1, &pointer, &length);
  gl.CompileShader(shader);
  GLint compiled = GL_FALSE;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &compiled);
  if (compiled != GL_TRUE) {
    std::string log = shader_log(gl, shader);
    const char* stage = kind == GL_VERTEX_SHADER ? "vertex" : "fragment";
    throw ReferenceError(std::string("the ") + stage + " shader of " + label + " does not compile in GL: " +
                             first_log_line(log),
                         log);
  }
  return shader;
}

using AttributeBindings = std::vector<std::pair<std::string, GLuint>>;

// Links a fresh program; returns 0 and sets `log` when GL refuses.
GLuint link_program(const GlFunctions& gl, GlObjects& objects, GLuint vertex_shader, GLuint fragment_shader,
                    const AttributeBindings& bindings, const std::vector<std::string>& feedback_names,
                    std::string& log) {
  GLuint program = objects.program();
  gl.AttachShader(program, vertex_shader);
  gl.AttachShader(program, fragment_shader);
  for (const auto& [name, location] : bindings) gl.BindAttribLocation(program, location, name.c_str());
  if (!feedback_names.empty()) {
    std::vector<const GLchar*> pointers;
    for (const std::string& name : feedback_names) pointers.push_back(name.c_str());
    gl.TransformFeedbackVaryings(program, static_cast<GLsizei>(pointers.size()), pointers.data(),
                                 GL_INTERLEAVED_ATTRIBS);
  }
  gl.LinkProgram(program);
  GLint linked = GL_FALSE;
  gl.GetProgramiv(program, GL_LINK_STATUS, &linked);
  if (linked == GL_TRUE) return program;
  log = program_log(gl, program);
  return 0;
}

// What transform feedback captures: gl_Position, then every varying the
// interpreter's vertex program writes, arrays element by element.
std::vector<std::string> feedback_names(const Program& vertex) {
  std::vector<std::string> names = {"gl_Position"};
  for (const Variable& varying : vertex.varyings) {
    if (varying.first_register == kNoRegister) continue;
    if (!varying.type.is_array()) {
      names.push_back(varying.name);
      continue;
    }
    for (uint32_t element = 0; element < varying.type.array_size; ++element)
      names.push_back(varying.name + "[" + std::to_string(element) + "]");
  }
  return names;
}

uint32_t gl_type_components(GLenum type) {
  switch (type) {
    case GL_FLOAT: case GL_INT: case GL_BOOL: return 1;
    case GL_FLOAT_VEC2: case GL_INT_VEC2: case GL_BOOL_VEC2: return 2;
    case GL_FLOAT_VEC3: case GL_INT_VEC3: case GL_BOOL_VEC3: return 3;
    case GL_FLOAT_VEC4: case GL_INT_VEC4: case GL_BOOL_VEC4: case GL_FLOAT_MAT2: return 4;
    case GL_FLOAT_MAT2x3: case GL_FLOAT_MAT3x2: return 6;
    case GL_FLOAT_MAT2x4: case GL_FLOAT_MAT4x2: return 8;
    case GL_FLOAT_MAT3: return 9;
    case GL_FLOAT_MAT3x4: case GL_FLOAT_MAT4x3: return 12;
    case GL_FLOAT_MAT4: return 16;
    default: return 0;
  }
}

// Attribute locations a matrix attribute takes: one per column.
uint32_t gl_type_locations(GLenum type) {
  switch (type) {
    case GL_FLOAT_MAT2: case GL_FLOAT_MAT2x3: case GL_FLOAT_MAT2x4: return 2;
    case GL_FLOAT_MAT3: case GL_FLOAT_MAT3x2: case GL_FLOAT_MAT3x4: return 3;
    case GL_FLOAT_MAT4: case GL_FLOAT_MAT4x2: case GL_FLOAT_MAT4x3: return 4;
    default: return 1;
  }
}

// The capture layout as GL linked it, which is what the buffer will hold.
void read_feedback_layout(const GlFunctions& gl, GLuint program, uint32_t vertex_count,
                          VertexOutputTable& outputs) {
  GLint count = 0, max_length = 0;
  gl.GetProgramiv(program, GL_TRANSFORM_FEEDBACK_VARYINGS, &count);
  gl.GetProgramiv(program, GL_TRANSFORM_FEEDBACK_VARYING_MAX_LENGTH, &max_length);
  std::string name(static_cast<size_t>(std::max(max_length, 1)), '\0');
  for (GLint i = 0; i < count; ++i) {
    GLsizei length = 0, size = 0;
    GLenum type = 0;
    gl.GetTransformFeedbackVarying(program, static_cast<GLuint>(i), static_cast<GLsizei>(name.size()), &length,
                                   &size, &type, name.data());
    outputs.names.emplace_back(name.data(), static_cast<size_t>(length));
    outputs.offsets.push_back(outputs.floats_per_vertex);
    outputs.sizes.push_back(gl_type_components(type) * static_cast<uint32_t>(size));
    outputs.floats_per_vertex += outputs.sizes.back();
  }
  outputs.vertex_count = vertex_count;
}

// Uploads one program's uniform registers, walking arrays and struct fields
// down to the names GL gives locations to ("lights[1].color").
class UniformUploader {
 public:
  UniformUploader(const GlFunctions& gl, GLuint program, const std::vector<Scalar>& registers,
                  std::vector<std::string>& warnings)
      : gl_(gl), program_(program), registers_(registers), warnings_(warnings) {}

  void upload(const std::string& name, const Type& type, uint32_t first_register) {
    if (type.is_array()) {
      Type element = type;
      element.array_size = 0;
      uint32_t stride = element.register_count();
      for (uint32_t i = 0; i < type.array_size; ++i)
        upload(name + "[" + std::to_string(i) + "]", element, first_register + i * stride);
      return;
    }
    if (type.base == Type::Base::Struct) {
      uint32_t field_register = first_register;
      for (const Type::Field& field : type.fields) {
        upload(name + "." + field.name, field.type, field_register);
        field_register += field.type.register_count();
      }
      return;
    }
    GLint location = gl_.GetUniformLocation(program_, name.c_str());
    if (location < 0) return;  // GL's compiler found it unused
    if (type.is_sampler()) {
      warnings_.push_back("reference driver: sampler '" + name + "' has no texture bound; it reads (0,0,0,1)");
      return;
    }
    uint32_t count = type.register_count();
    if (static_cast<size_t>(first_register) + count > registers_.size()) {
      warnings_.push_back("reference driver: uniform '" + name + "' lies outside the program's registers; not set");
      return;
    }
    if (type.base == Type::Base::Float) {
      std::vector<GLfloat> values(count);
      for (uint32_t i = 0; i < count; ++i) values[i] = registers_[first_register + i].f;
      if (type.is_matrix())
        upload_matrix(location, type.matrix_columns, type.vector_size, values.data());
      else
        upload_floats(location, type.vector_size, values.data());
      return;
    }
    // Ints and bools (registers holding 0 or 1) both go through glUniform*i.
    std::vector<GLint> values(count);
    for (uint32_t i = 0; i < count; ++i) values[i] = registers_[first_register + i].i;
    upload_ints(location, type.vector_size, values.data());
  }

 private:
  void upload_floats(GLint location, int size, const GLfloat* values) {
    switch (size) {
      case 1: gl_.Uniform1fv(location, 1, values); break;
      case 2: gl_.Uniform2fv(location, 1, values); break;
      case 3: gl_.Uniform3fv(location, 1, values); break;
      default: gl_.Uniform4fv(location, 1, values); break;
    }
  }
  void upload_ints(GLint location, int size, const GLint* values) {
    switch (size) {
      case 1: gl_.Uniform1iv(location, 1, values); break;
      case 2: gl_.Uniform2iv(location, 1, values); break;
      case 3: gl_.Uniform3iv(location, 1, values); break;
      default: gl_.Uniform4iv(location, 1, values); break;
    }
  }
  // Registers are column-major, as GL expects with transpose off.
  void upload_matrix(GLint location, int columns, int rows, const GLfloat* values) {
    switch (columns * 10 + rows) {
      case 22: gl_.UniformMatrix2fv(location, 1, GL_FALSE, values); break;
      case 33: gl_.UniformMatrix3fv(location, 1, GL_FALSE, values); break;
      case 44: gl_.UniformMatrix4fv(location, 1, GL_FALSE, values); break;
      case 23: gl_.UniformMatrix2x3fv(location, 1, GL_FALSE, values); break;
      case 24: gl_.UniformMatrix2x4fv(location, 1, GL_FALSE, values); break;
      case 32: gl_.UniformMatrix3x2fv(location, 1, GL_FALSE, values); break;
      case 34: gl_.UniformMatrix3x4fv(location, 1, GL_FALSE, values); break;
      case 42: gl_.UniformMatrix4x2fv(location, 1, GL_FALSE, values); break;
      case 43: gl_.UniformMatrix4x3fv(location, 1, GL_FALSE, values); break;
      default: break;
    }
  }

  const GlFunctions& gl_;
  GLuint program_;
  const std::vector<Scalar>& registers_;
  std::vector<std::string>& warnings_;
};

void upload_uniforms(const GlFunctions& gl, GLuint gl_program, const Program& program, const Mesh& mesh,
                     const Camera& camera, int height, std::vector<std::string>& warnings) {
  std::vector<UniformAssignment> assignments =
      resolve_uniforms(program, *mesh.material, mesh_transforms(mesh, camera), warnings);
  set_points_scale(program, *mesh.material, height, assignments);
  std::vector<Scalar> registers(program.register_count(), Scalar{});
  for (const UniformAssignment& assignment : assignments)
    if (assignment.reg < registers.size()) registers[assignment.reg] = assignment.value;
  UniformUploader uploader(gl, gl_program, registers, warnings);
  for (const Variable& uniform : program.uniforms)
    if (uniform.first_register != kNoRegister) uploader.upload(uniform.name, uniform.type, uniform.first_register);
}

GLuint upload_array_buffer(const GlFunctions& gl, GlObjects& objects, const std::vector<float>& data) {
  GLuint buffer = objects.buffer();
  gl.BindBuffer(GL_ARRAY_BUFFER, buffer);
  gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW);
  return buffer;
}

// Feeds every attribute: the geometry's arrays at their bound locations, and
// (0,0,0,1) for an active attribute the geometry lacks, as WebGL reads it.
// Location 0 always gets an array: a compatibility context draws nothing
// when generic attribute 0 (which aliases gl_Vertex) has none.
void set_up_vertex_arrays(const GlFunctions& gl, GlObjects& objects, PreparedMesh& prepared,
                          const AttributeBindings& bindings) {
  const Geometry& geometry = *prepared.source->mesh->geometry;
  prepared.vertex_array = objects.vertex_array();
  gl.BindVertexArray(prepared.vertex_array);

  bool location_zero_fed = false;
  for (const auto& [name, location] : bindings) {
    const VertexAttribute* attribute = geometry.find(name);
    upload_array_buffer(gl, objects, attribute->data);
    gl.EnableVertexAttribArray(location);
    gl.VertexAttribPointer(location, attribute->item_size, GL_FLOAT, GL_FALSE, 0, nullptr);
    if (location == 0) location_zero_fed = true;
  }

  GLint active = 0, max_length = 0;
  gl.GetProgramiv(prepared.program, GL_ACTIVE_ATTRIBUTES, &active);
  gl.GetProgramiv(prepared.program, GL_ACTIVE_ATTRIBUTE_MAX_LENGTH, &max_length);
  std::string name(static_cast<size_t>(std::max(max_length, 1)), '\0');
  for (GLint i = 0; i < active; ++i) {
    GLsizei length = 0;
    GLint size = 0;
    GLenum type = 0;
    gl.GetActiveAttrib(prepared.program, static_cast<GLuint>(i), static_cast<GLsizei>(name.size()), &length, &size,
                       &type, name.data());
    std::string attribute_name(name.data(), static_cast<size_t>(length));
    if (attribute_name.rfind("gl_", 0) == 0) continue;
    auto bound = std::find_if(bindings.begin(), bindings.end(),
                              [&](const auto& binding) { return binding.first == attribute_name; });
    if (bound != bindings.end()) continue;
    GLint location = gl.GetAttribLocation(prepared.program, attribute_name.c_str());
    if (location < 0) continue;
    // Active in GL but not in the interpreter's interface: feed it anyway,
    // at the location GL chose.
    if (const VertexAttribute* attribute = geometry.find(attribute_name)) {
      upload_array_buffer(gl, objects, attribute->data);
      gl.EnableVertexAttribArray(static_cast<GLuint>(location));
      gl.VertexAttribPointer(static_cast<GLuint>(location), attribute->item_size, GL_FLOAT, GL_FALSE, 0, nullptr);
      if (location == 0) location_zero_fed = true;
      continue;
    }
    for (uint32_t column = 0; column < gl_type_locations(type); ++column) {
      // Location 0 gets the constant array below instead: glVertexAttrib on
      // attribute 0 would emit a vertex in a compatibility context.
      GLuint column_location = static_cast<GLuint>(location) + column;
      if (column_location != 0) prepared.constant_locations.push_back(column_location);
    }
  }
  if (!location_zero_fed) {
    std::vector<float> constant(static_cast<size_t>(geometry.vertex_count) * 4, 0.0f);
    for (size_t vertex = 0; vertex < geometry.vertex_count; ++vertex) constant[vertex * 4 + 3] = 1.0f;
    upload_array_buffer(gl, objects, constant);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
  }

  if (!geometry.index.empty()) {
    GLuint index_buffer = objects.buffer();
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, index_buffer);
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(geometry.index.size() * sizeof(uint32_t)),
                  geometry.index.data(), GL_STATIC_DRAW);
  }
  gl.BindVertexArray(0);
  gl.BindBuffer(GL_ARRAY_BUFFER, 0);
}

void check_gl_error(const GlFunctions& gl, const std::string& doing) {
  GLenum error = gl.GetError();
  if (error != GL_NO_ERROR) throw ReferenceError("GL error " + gl_error_name(error) + " " + doing);
}

PreparedMesh prepare_mesh(const GlFunctions& gl, GlObjects& objects, const ReferenceScene& scene, size_t index,
                          std::vector<std::string>& warnings) {
  const ReferenceMesh& source = scene.meshes[index];
  const Mesh& mesh = *source.mesh;
  const Geometry& geometry = *mesh.geometry;
  std::string label = mesh_label(source, index);
  PreparedMesh prepared;
  prepared.source = &source;
  prepared.index = index;

  GLuint vertex_shader = compile_shader(gl, objects, GL_VERTEX_SHADER, source.vertex_source, label);
  GLuint fragment_shader = compile_shader(gl, objects, GL_FRAGMENT_SHADER, source.fragment_source, label);

  // The geometry's attributes the shader declares get the first locations,
  // so that location 0 is a real array whenever there is one.
  GLint max_attributes = 16;
  gl.GetIntegerv(GL_MAX_VERTEX_ATTRIBS, &max_attributes);
  AttributeBindings bindings;
  for (const VertexAttribute& attribute : geometry.attributes) {
    if (source.vertex->find_attribute(attribute.name) == nullptr) continue;
    if (static_cast<GLint>(bindings.size()) >= max_attributes) break;
    bindings.emplace_back(attribute.name, static_cast<GLuint>(bindings.size()));
  }

  std::vector<std::string> captured;
  if (scene.capture_vertex_outputs && geometry.vertex_count > 0) captured = feedback_names(*source.vertex);
  std::string log;
  prepared.program = link_program(gl, objects, vertex_shader, fragment_shader, bindings, captured, log);
  if (prepared.program == 0 && !captured.empty()) {
    // Keep the picture even when GL will not capture these varyings.
    warnings.push_back("reference driver: transform feedback of " + label + " refused: " + first_log_line(log));
    captured.clear();
    prepared.program = link_program(gl, objects, vertex_shader, fragment_shader, bindings, captured, log);
  }
  if (prepared.program == 0)
    throw ReferenceError("the shaders of " + label + " do not link in GL: " + first_log_line(log), log);
  prepared.captures = !captured.empty();
  if (prepared.captures) read_feedback_layout(gl, prepared.program, geometry.vertex_count, prepared.outputs);

  set_up_vertex_arrays(gl, objects, prepared, bindings);

  gl.UseProgram(prepared.program);
  upload_uniforms(gl, prepared.program, *source.vertex, mesh, *scene.camera, scene.height, warnings);
  upload_uniforms(gl, prepared.program, *source.fragment, mesh, *scene.camera, scene.height, warnings);
  gl.UseProgram(0);
  check_gl_error(gl, "preparing " + label);
  return prepared;
}

void bind_mesh_inputs(const GlFunctions& gl, const PreparedMesh& prepared) {
  gl.UseProgram(prepared.program);
  gl.BindVertexArray(prepared.vertex_array);
  // Current attribute values are context state, not vertex array state.
  for (GLuint location : prepared.constant_locations) gl.VertexAttrib4f(location, 0.0f, 0.0f, 0.0f, 1.0f);
}

// Each unique vertex once, as a point, with rasterization off.
void capture_vertex_outputs(const GlFunctions& gl, GlObjects& objects, PreparedMesh& prepared,
                            std::vector<std::string>& warnings) {
  VertexOutputTable& outputs = prepared.outputs;
  size_t float_count = static_cast<size_t>(outputs.vertex_count) * outputs.floats_per_vertex;
  if (float_count == 0) return;
  bind_mesh_inputs(gl, prepared);
  GLuint buffer = objects.buffer();
  gl.BindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, buffer);
  gl.BufferData(GL_TRANSFORM_FEEDBACK_BUFFER, static_cast<GLsizeiptr>(float_count * sizeof(float)), nullptr,
                GL_STATIC_READ);
  gl.BindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, buffer);
  GLuint query = objects.query();
  gl.Enable(GL_RASTERIZER_DISCARD);
  gl.BeginQuery(GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN, query);
  gl.BeginTransformFeedback(GL_POINTS);
  gl.DrawArrays(GL_POINTS, 0, static_cast<GLsizei>(outputs.vertex_count));
  gl.EndTransformFeedback();
  gl.EndQuery(GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN);
  gl.Disable(GL_RASTERIZER_DISCARD);
  GLuint written = 0;
  gl.GetQueryObjectuiv(query, GL_QUERY_RESULT, &written);
  outputs.values.assign(float_count, 0.0f);
  gl.GetBufferSubData(GL_TRANSFORM_FEEDBACK_BUFFER, 0, static_cast<GLsizeiptr>(float_count * sizeof(float)),
                      outputs.values.data());
  gl.BindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
  gl.BindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, 0);
  gl.BindVertexArray(0);
  gl.UseProgram(0);
  if (written != outputs.vertex_count) {
    warnings.push_back("reference driver: transform feedback of " + mesh_label(*prepared.source, prepared.index) +
                       " wrote " + std::to_string(written) + " of " + std::to_string(outputs.vertex_count) +
                       " vertices; outputs dropped");
    outputs = VertexOutputTable{};
  }
}

GLenum primitive_mode(PrimitiveKind kind) {
  switch (kind) {
    case PrimitiveKind::Lines: return GL_LINES;
    case PrimitiveKind::LineStrip: return GL_LINE_STRIP;
    case PrimitiveKind::LineLoop: return GL_LINE_LOOP;
    case PrimitiveKind::Points: return GL_POINTS;
    case PrimitiveKind::Triangles: break;
  }
  return GL_TRIANGLES;
}

// The per-draw state three.js r92's WebGLState sets for a material.
void apply_material_state(const GlFunctions& gl, const Mesh& mesh) {
  const Material& material = *mesh.material;
  if (material.side == Side::Double) {
    gl.Disable(GL_CULL_FACE);
  } else {
    gl.Enable(GL_CULL_FACE);
    gl.CullFace(GL_BACK);
  }
  // three.js r92 (WebGLState.setMaterial, setFlipSided): BackSide flips the
  // front face to clockwise and still culls back faces, so the faces it draws
  // read gl_FrontFacing = true; a mirroring world matrix flips it once more.
  bool clockwise = (material.side == Side::Back) != (glm::determinant(mesh.world) < 0.0f);
  gl.FrontFace(clockwise ? GL_CW : GL_CCW);
  if (material.depth_test) {
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LEQUAL);
  } else {
    gl.Disable(GL_DEPTH_TEST);
  }
  gl.DepthMask(material.depth_write ? GL_TRUE : GL_FALSE);
  if (material.transparent) {
    gl.Enable(GL_BLEND);
    gl.BlendEquation(GL_FUNC_ADD);
    gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  } else {
    gl.Disable(GL_BLEND);
  }
  GLboolean color_write = material.color_write ? GL_TRUE : GL_FALSE;
  gl.ColorMask(color_write, color_write, color_write, color_write);
}

// With `mark_covered`, the stencil test marks every pixel a fragment
// reached; an application's frame (time_application_frames) leaves it off,
// as three.js r92 does.
void draw_frame(const GlFunctions& gl, const ReferenceScene& scene, const std::vector<PreparedMesh>& prepared,
                bool mark_covered = true) {
  gl.Viewport(0, 0, scene.width, scene.height);
  // Clears obey the write masks, so open them all first.
  gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  gl.DepthMask(GL_TRUE);
  gl.StencilMask(0xff);
  const glm::vec3 background = scene.scene->background;
  gl.ClearColor(background.r, background.g, background.b, 1.0f);
  gl.ClearDepth(1.0);
  gl.ClearStencil(0);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  if (mark_covered) {
    // Stencil 1 marks every pixel a fragment reached past all tests.
    gl.Enable(GL_STENCIL_TEST);
    gl.StencilFunc(GL_ALWAYS, 1, 0xff);
    gl.StencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
  } else {
    gl.Disable(GL_STENCIL_TEST);
  }
  for (const PreparedMesh& mesh : prepared) {
    const Mesh& scene_mesh = *mesh.source->mesh;
    const Geometry& geometry = *scene_mesh.geometry;
    bind_mesh_inputs(gl, mesh);
    apply_material_state(gl, scene_mesh);
    GLenum mode = primitive_mode(scene_mesh.primitive);
    if (!geometry.index.empty())
      gl.DrawElements(mode, static_cast<GLsizei>(geometry.index.size()), GL_UNSIGNED_INT, nullptr);
    else if (geometry.vertex_count > 0)
      gl.DrawArrays(mode, 0, static_cast<GLsizei>(geometry.vertex_count));
    check_gl_error(gl, "drawing " + mesh_label(*mesh.source, mesh.index));
  }
  gl.BindVertexArray(0);
  gl.UseProgram(0);
  gl.Finish();
}

// Reads colour, depth and stencil, turning GL's bottom-up rows top-down.
Framebuffer read_framebuffer(const GlFunctions& gl, int width, int height) {
  size_t pixels = static_cast<size_t>(width) * height;
  std::vector<uint8_t> rgba(pixels * 4), stencil(pixels);
  std::vector<float> depth(pixels);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  gl.ReadPixels(0, 0, width, height, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
  gl.ReadPixels(0, 0, width, height, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, stencil.data());
  check_gl_error(gl, "reading the frame back");

  Framebuffer frame;
  frame.width = width;
  frame.height = height;
  frame.color.resize(pixels * 4);
  frame.depth.resize(pixels);
  frame.covered.resize(pixels);
  for (int row = 0; row < height; ++row) {
    size_t gl_row = static_cast<size_t>(height - 1 - row) * width;
    size_t image_row = static_cast<size_t>(row) * width;
    for (int column = 0; column < width; ++column) {
      size_t from = gl_row + column, to = image_row + column;
      for (int channel = 0; channel < 4; ++channel) frame.color[to * 4 + channel] = rgba[from * 4 + channel] / 255.0f;
      frame.depth[to] = depth[from];
      frame.covered[to] = stencil[from] != 0 ? 1 : 0;
    }
  }
  return frame;
}

// Keeps the first of each repeated warning: both stages report a uniform
// the material lacks.
std::vector<std::string> without_repeats(const std::vector<std::string>& warnings) {
  std::vector<std::string> unique;
  std::set<std::string> seen;
  for (const std::string& warning : warnings)
    if (seen.insert(warning).second) unique.push_back(warning);
  return unique;
}

void validate_geometry(const Geometry& geometry, const std::string& label) {
  for (const VertexAttribute& attribute : geometry.attributes) {
    if (attribute.item_size < 1 || attribute.item_size > 4)
      throw ReferenceError("attribute '" + attribute.name + "' of " + label + " has item size " +
                           std::to_string(attribute.item_size) + "; GL takes 1 to 4");
    if (attribute.data.size() < static_cast<size_t>(geometry.vertex_count) * attribute.item_size)
      throw ReferenceError("attribute '" + attribute.name + "' of " + label + " holds " +
                           std::to_string(attribute.data.size()) + " floats, fewer than " +
                           std::to_string(geometry.vertex_count) + " vertices need");
  }
  for (uint32_t index : geometry.index)
    if (index >= geometry.vertex_count)
      throw ReferenceError("index " + std::to_string(index) + " of " + label + " is past its " +
                           std::to_string(geometry.vertex_count) + " vertices");
  constexpr uint32_t kMaxDrawCount = 0x7fffffff;  // GLsizei
  if (geometry.vertex_count > kMaxDrawCount || geometry.index.size() > kMaxDrawCount)
    throw ReferenceError(label + " has more vertices than one GL draw call takes");
}

}  // namespace

void validate_reference_scene(const ReferenceScene& scene) {
  if (scene.scene == nullptr || scene.camera == nullptr)
    throw ReferenceError("the reference scene needs a scene and a camera");
  if (scene.width < 1 || scene.height < 1 || scene.width > kMaxFramebufferSide || scene.height > kMaxFramebufferSide)
    throw ReferenceError("frame size " + std::to_string(scene.width) + "x" + std::to_string(scene.height) +
                         " is outside 1.." + std::to_string(kMaxFramebufferSide));
  for (size_t index = 0; index < scene.meshes.size(); ++index) {
    const ReferenceMesh& mesh = scene.meshes[index];
    std::string label = mesh_label(mesh, index);
    if (mesh.mesh == nullptr || mesh.mesh->geometry == nullptr || mesh.mesh->material == nullptr)
      throw ReferenceError(label + " has no mesh, geometry or material");
    if (!mesh.mesh->visible) continue;
    if (mesh.vertex == nullptr || mesh.fragment == nullptr || mesh.vertex->stage != Stage::Vertex ||
        mesh.fragment->stage != Stage::Fragment)
      throw ReferenceError(label + " needs the interpreter's vertex and fragment programs");
    validate_geometry(*mesh.mesh->geometry, label);
  }
}

std::string versioned_source(const std::string& source) {
  size_t start = source.find_first_not_of(" \t\r\n");
  if (start != std::string::npos && source.compare(start, 8, "#version") == 0) return source;
  return "#version 100\n" + source;
}

namespace {

// Validates, drops GL errors left by earlier calls and sets the state WebGL
// keeps; returns GL_RENDERER.
std::string begin_reference_draw(const GlFunctions& gl, const ReferenceScene& scene,
                                 std::vector<std::string>& warnings) {
  validate_reference_scene(scene);
  // Bounded: without a context GL may report an error forever.
  for (int pending = 0; pending < 32 && gl.GetError() != GL_NO_ERROR; ++pending) {
  }
  const GLubyte* renderer = gl.GetString(GL_RENDERER);
  if (renderer == nullptr) throw ReferenceError("no GL context is current for the reference driver");
  // WebGL has no dithering in practice and always draws points as sprites
  // with the shader's gl_PointSize; a compatibility context needs asking.
  gl.Disable(GL_DITHER);
  gl.Disable(GL_RASTERIZER_DISCARD);
  gl.Enable(GL_VERTEX_PROGRAM_POINT_SIZE);
  gl.Enable(GL_POINT_SPRITE);
  // GLES 2.0 §3.3 puts gl_PointCoord's origin at the upper left; it is the
  // default of desktop GL's GL_POINT_SPRITE_COORD_ORIGIN too.
  GLint sprite_origin = GL_UPPER_LEFT;
  gl.GetIntegerv(GL_POINT_SPRITE_COORD_ORIGIN, &sprite_origin);
  if (sprite_origin != GL_UPPER_LEFT)
    warnings.push_back("reference driver: gl_PointCoord's origin is not the upper left; point sprites differ");
  return reinterpret_cast<const char*>(renderer);
}

std::vector<PreparedMesh> prepare_meshes(const GlFunctions& gl, GlObjects& objects, const ReferenceScene& scene,
                                         std::vector<std::string>& warnings) {
  std::vector<PreparedMesh> prepared;
  for (size_t index = 0; index < scene.meshes.size(); ++index)
    // three.js leaves a frustum-culled object out before any GL call.
    if (scene.meshes[index].mesh->visible && !culled_by_frustum(*scene.meshes[index].mesh, *scene.camera))
      prepared.push_back(prepare_mesh(gl, objects, scene, index, warnings));
  return prepared;
}

}  // namespace

ReferenceFrame draw_reference_scene(const GlFunctions& gl, const ReferenceScene& scene) {
  std::vector<std::string> warnings;
  ReferenceFrame result;
  result.renderer = begin_reference_draw(gl, scene, warnings);
  result.vertex_outputs.resize(scene.meshes.size());

  GlObjects objects(gl);
  std::vector<PreparedMesh> prepared = prepare_meshes(gl, objects, scene, warnings);
  for (PreparedMesh& mesh : prepared) {
    if (!mesh.captures) continue;
    capture_vertex_outputs(gl, objects, mesh, warnings);
    check_gl_error(gl, "capturing the vertex outputs of " + mesh_label(*mesh.source, mesh.index));
    result.vertex_outputs[mesh.index] = std::move(mesh.outputs);
  }

  if (scene.warm_up) draw_frame(gl, scene, prepared);
  auto started = std::chrono::steady_clock::now();
  draw_frame(gl, scene, prepared);
  result.draw_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();

  result.frame = read_framebuffer(gl, scene.width, scene.height);
  gl.Disable(GL_STENCIL_TEST);
  result.warnings = without_repeats(warnings);
  return result;
}

ApplicationFrames time_application_frames(const GlFunctions& gl, const ReferenceScene& scene, int frames) {
  if (frames < 1) throw ReferenceError("time_application_frames needs at least one frame");
  std::vector<std::string> warnings;
  ApplicationFrames result;
  result.renderer = begin_reference_draw(gl, scene, warnings);
  GlObjects objects(gl);
  ReferenceScene drawn = scene;
  drawn.capture_vertex_outputs = false;
  const std::vector<PreparedMesh> prepared = prepare_meshes(gl, objects, drawn, warnings);
  // llvmpipe compiles its shader variants at the first draw call, as a
  // browser's driver does once per page, not per frame.
  draw_frame(gl, drawn, prepared, false);
  for (int frame = 0; frame < frames; ++frame) {
    const auto started = std::chrono::steady_clock::now();
    draw_frame(gl, drawn, prepared, false);
    result.frame_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count());
  }
  result.frame = read_framebuffer(gl, scene.width, scene.height);
  result.warnings = without_repeats(warnings);
  return result;
}

std::vector<float> float_rows_top_down(const float* bottom_up, int width, int height) {
  const size_t row_floats = static_cast<size_t>(width) * 4;
  std::vector<float> top_down(row_floats * static_cast<size_t>(height));
  for (int row = 0; row < height; ++row)
    std::memcpy(top_down.data() + static_cast<size_t>(row) * row_floats,
                bottom_up + static_cast<size_t>(height - 1 - row) * row_floats, row_floats * sizeof(float));
  return top_down;
}

}  // namespace glint
