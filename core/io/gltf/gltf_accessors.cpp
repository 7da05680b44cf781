#include "core/io/gltf/gltf_accessors.h"

#include <algorithm>
#include <cstring>
#include <limits>

namespace styleerd::gltf {

namespace {

constexpr size_t kMaxAccessorElements = size_t{1} << 26;

int component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

// One component as a float; normalized integers map to [-1, 1] or [0, 1] (spec 3.11).
float read_component(const unsigned char* p, int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return std::max(v / 127.0f, -1.0f);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return *p / 255.0f;
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return std::max(v / 32767.0f, -1.0f);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return v / 65535.0f;
    }
    default:
      return 0.0f;
  }
}

uint32_t read_index(const unsigned char* p, int component_type) {
  if (component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) return *p;
  if (component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
    uint16_t v;
    std::memcpy(&v, p, 2);
    return v;
  }
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

}  // namespace

Result<const unsigned char*> view_bytes(const Model& model, int view, uint64_t offset,
                                        uint64_t needed, const std::string& what,
                                        const std::string& path) {
  if (view < 0 || view >= static_cast<int>(model.bufferViews.size())) {
    return file_error(path, what + ": bufferView " + std::to_string(view) + " does not exist");
  }
  const tinygltf::BufferView& v = model.bufferViews[view];
  if (v.buffer < 0 || v.buffer >= static_cast<int>(model.buffers.size())) {
    return file_error(path, "bufferView " + std::to_string(view) + ": buffer " +
                                std::to_string(v.buffer) + " does not exist");
  }
  const std::vector<unsigned char>& data = model.buffers[v.buffer].data;
  if (uint64_t{v.byteOffset} + v.byteLength > data.size()) {
    return file_error(path, "bufferView " + std::to_string(view) + " (bytes " +
                                std::to_string(v.byteOffset) + ".." +
                                std::to_string(v.byteOffset + v.byteLength) +
                                ") lies beyond the end of buffer " + std::to_string(v.buffer) +
                                " (" + std::to_string(data.size()) + " bytes)");
  }
  if (offset + needed > v.byteLength) {
    return file_error(path, what + " needs bytes " + std::to_string(offset) + ".." +
                                std::to_string(offset + needed) + " of bufferView " +
                                std::to_string(view) + ", which holds " +
                                std::to_string(v.byteLength) + " (accessor out of range)");
  }
  return data.data() + v.byteOffset + offset;
}

namespace {

// Accessor `index` when it exists, has elements of `expected_type` and not too many of them;
// `what` is set to how messages name it.
Result<const tinygltf::Accessor*> typed_accessor(const Model& model, int index, int expected_type,
                                                 const std::string& context,
                                                 const std::string& path, std::string& what) {
  if (index < 0 || index >= static_cast<int>(model.accessors.size())) {
    return file_error(path, context + ": accessor " + std::to_string(index) + " does not exist");
  }
  const tinygltf::Accessor& a = model.accessors[index];
  what = context + ": accessor " + std::to_string(index);
  if (a.type != expected_type) {
    const int components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
    return file_error(
        path,
        what + " has " + std::to_string(components) + " components per element, expected " +
            std::to_string(tinygltf::GetNumComponentsInType(static_cast<uint32_t>(expected_type))));
  }
  if (a.count > kMaxAccessorElements) {
    return file_error(path, what + " has " + std::to_string(a.count) + " elements, too many");
  }
  return &a;
}

// The first byte of an accessor's elements (`element` bytes each) and their stride, after
// checking that every element lies inside its buffer view.
struct Elements {
  const unsigned char* base = nullptr;
  uint64_t stride = 0;
};
Result<Elements> element_bytes(const Model& model, const tinygltf::Accessor& a, uint64_t element,
                               const std::string& what, const std::string& path) {
  const tinygltf::BufferView* view = a.bufferView < static_cast<int>(model.bufferViews.size())
                                         ? &model.bufferViews[a.bufferView]
                                         : nullptr;
  const uint64_t stride = view && view->byteStride ? view->byteStride : element;
  if (stride < element) {
    return file_error(
        path, what + ": byteStride " + std::to_string(stride) + " is smaller than an element");
  }
  const uint64_t count = a.count;
  const uint64_t needed = count == 0 ? 0 : (count - 1) * stride + element;
  Result<const unsigned char*> base =
      view_bytes(model, a.bufferView, a.byteOffset, needed, what, path);
  if (!base) return Error{base.error()};
  return Elements{*base, stride};
}

}  // namespace

Result<std::vector<float>> read_floats(const Model& model, int index, int expected_type,
                                       bool allow_normalized, const std::string& context,
                                       const std::string& path) {
  std::string what;
  Result<const tinygltf::Accessor*> found =
      typed_accessor(model, index, expected_type, context, path, what);
  if (!found) return Error{found.error()};
  const tinygltf::Accessor& a = **found;
  const int components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  const int ct = a.componentType;
  const bool is_float = ct == TINYGLTF_COMPONENT_TYPE_FLOAT;
  const bool is_normalized_int = a.normalized && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT &&
                                 component_size(ct) > 0 && ct != TINYGLTF_COMPONENT_TYPE_FLOAT;
  if (!is_float && !(allow_normalized && is_normalized_int)) {
    return file_error(path, what + " has component type " + std::to_string(ct) + ", expected " +
                                (allow_normalized ? "float or a normalized integer" : "float"));
  }
  const uint64_t element = static_cast<uint64_t>(components) * component_size(ct);
  const uint64_t count = a.count;
  std::vector<float> out;
  if (a.bufferView < 0) {
    if (!a.sparse.isSparse) return file_error(path, what + " has no bufferView");
    out.assign(count * components, 0.0f);
  } else {
    Result<Elements> elements = element_bytes(model, a, element, what, path);
    if (!elements) return Error{elements.error()};
    const unsigned char* base = elements->base;
    const uint64_t stride = elements->stride;
    out.resize(count * components);
    for (uint64_t i = 0; i < count; ++i) {
      for (int c = 0; c < components; ++c) {
        out[i * components + c] = read_component(base + i * stride + c * component_size(ct), ct);
      }
    }
  }
  if (a.sparse.isSparse) {
    const auto& sparse = a.sparse;
    const uint64_t n = sparse.count < 0 ? 0 : static_cast<uint64_t>(sparse.count);
    if (n > count) return file_error(path, what + ": more sparse values than elements");
    const int index_size = component_size(sparse.indices.componentType);
    if (index_size == 0 || sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
        sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
        sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_SHORT) {
      return file_error(path, what + ": sparse indices must be unsigned integers");
    }
    Result<const unsigned char*> indices =
        view_bytes(model, sparse.indices.bufferView, std::max(0, sparse.indices.byteOffset),
                   n * index_size, what + " sparse indices", path);
    if (!indices) return Error{indices.error()};
    Result<const unsigned char*> values =
        view_bytes(model, sparse.values.bufferView, std::max(0, sparse.values.byteOffset),
                   n * element, what + " sparse values", path);
    if (!values) return Error{values.error()};
    for (uint64_t i = 0; i < n; ++i) {
      const uint32_t target = read_index(*indices + i * index_size, sparse.indices.componentType);
      if (target >= count) return file_error(path, what + ": sparse index out of range");
      for (int c = 0; c < components; ++c) {
        out[target * components + c] =
            read_component(*values + i * element + c * component_size(ct), ct);
      }
    }
  }
  return out;
}

Result<std::vector<uint32_t>> read_unsigned(const Model& model, int index, int expected_type,
                                            const std::string& context, const std::string& path) {
  std::string what;
  Result<const tinygltf::Accessor*> found =
      typed_accessor(model, index, expected_type, context, path, what);
  if (!found) return Error{found.error()};
  const tinygltf::Accessor& a = **found;
  const int ct = a.componentType;
  if (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
    return file_error(path, what + " has component type " + std::to_string(ct) +
                                ", expected an unsigned integer");
  }
  if (a.bufferView < 0) return file_error(path, what + " has no bufferView");
  if (a.sparse.isSparse) return file_error(path, what + " is sparse, which is not supported here");
  const int components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  const uint64_t size = static_cast<uint64_t>(component_size(ct));
  Result<Elements> elements = element_bytes(model, a, components * size, what, path);
  if (!elements) return Error{elements.error()};
  std::vector<uint32_t> out(a.count * components);
  for (uint64_t i = 0; i < a.count; ++i) {
    for (int c = 0; c < components; ++c) {
      out[i * components + c] = read_index(elements->base + i * elements->stride + c * size, ct);
    }
  }
  return out;
}

size_t append_bytes(Model& out, const void* bytes, size_t size) {
  std::vector<unsigned char>& data = out.buffers[0].data;
  while (data.size() % 4 != 0) data.push_back(0);  // accessor data is 4-byte aligned
  const size_t offset = data.size();
  const auto* begin = static_cast<const unsigned char*>(bytes);
  data.insert(data.end(), begin, begin + size);
  return offset;
}

int add_view(Model& out, const void* bytes, size_t size) {
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = append_bytes(out, bytes, size);
  view.byteLength = size;
  out.bufferViews.push_back(view);
  return static_cast<int>(out.bufferViews.size()) - 1;
}

int add_float_accessor(Model& out, const std::vector<float>& values, int type, bool min_max) {
  const int components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(type));
  tinygltf::Accessor accessor;
  accessor.bufferView = add_view(out, values.data(), values.size() * sizeof(float));
  accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  accessor.type = type;
  accessor.count = values.size() / components;
  if (min_max) {
    accessor.minValues.assign(components, std::numeric_limits<double>::infinity());
    accessor.maxValues.assign(components, -std::numeric_limits<double>::infinity());
    for (size_t i = 0; i < values.size(); ++i) {
      double& lo = accessor.minValues[i % components];
      double& hi = accessor.maxValues[i % components];
      lo = std::min<double>(lo, values[i]);
      hi = std::max<double>(hi, values[i]);
    }
  }
  out.accessors.push_back(accessor);
  return static_cast<int>(out.accessors.size()) - 1;
}

}  // namespace styleerd::gltf
