// Reading and writing glTF accessors (core/io/gltf/ only). tinygltf does not check accessor
// ranges, so every byte we read is bounds-checked here first.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/io/gltf/gltf_document.h"

namespace styleerd::gltf {

// Start of `needed` bytes at `offset` inside buffer view `view`, after checking that they lie
// inside the view and the view inside its buffer.
Result<const unsigned char*> view_bytes(const Model& model, int view, uint64_t offset,
                                        uint64_t needed, const std::string& what,
                                        const std::string& path);

// Reads accessor `index` as floats (count x components), with every range checked.
// Integer components are accepted only when normalized and allow_normalized is set.
Result<std::vector<float>> read_floats(const Model& model, int index, int expected_type,
                                       bool allow_normalized, const std::string& context,
                                       const std::string& path);

// Reads accessor `index` of unsigned integers (UNSIGNED_BYTE, _SHORT or _INT, not
// normalized: indices, JOINTS_n) as count x components values, with every range checked.
Result<std::vector<uint32_t>> read_unsigned(const Model& model, int index, int expected_type,
                                            const std::string& context, const std::string& path);

// Appends bytes to buffer 0, 4-byte aligned; returns their offset.
size_t append_bytes(Model& out, const void* bytes, size_t size);

// A new buffer view over bytes appended to buffer 0; returns its index.
int add_view(Model& out, const void* bytes, size_t size);

// A new float accessor (with min/max when asked) over values appended to buffer 0.
int add_float_accessor(Model& out, const std::vector<float>& values, int type, bool min_max);

}  // namespace styleerd::gltf
