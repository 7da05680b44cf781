#include "core/io/motion_file.h"

#include <filesystem>

#include "core/io/bvh_reader.h"
#include "core/io/bvh_writer.h"
#include "core/io/gltf/gltf_reader.h"
#include "core/io/gltf/gltf_writer.h"
#include "core/motion/lower_case.h"

namespace styleerd {

std::string file_extension(const std::string& path) {
  return lower_case(std::filesystem::path(path).extension().string());
}

bool is_motion_file(const std::string& path) {
  const std::string ext = file_extension(path);
  return ext == ".bvh" || ext == ".gltf" || ext == ".glb";
}

Result<Clip> read_motion(const std::string& path, const ReadOptions& options) {
  const std::string ext = file_extension(path);
  if (ext == ".bvh") return BvhReader::read_file(path, options);
  if (ext == ".gltf" || ext == ".glb") return GltfReader::read_file(path, options);
  return Error{path + ": unknown file type '" + ext + "' (expected .bvh, .gltf or .glb)"};
}

Result<MotionFileInfo> read_motion_info(const std::string& path) {
  const std::string ext = file_extension(path);
  if (ext == ".bvh") {
    if (!std::filesystem::exists(path)) return Error{path + ": no such file"};
    return MotionFileInfo{{std::filesystem::path(path).stem().string()}};
  }
  if (ext == ".gltf" || ext == ".glb") {
    Result<std::vector<std::string>> names = GltfReader::animation_names(path);
    if (!names) return Error{names.error()};
    return MotionFileInfo{std::move(names).value()};
  }
  return Error{path + ": unknown file type '" + ext + "' (expected .bvh, .gltf or .glb)"};
}

Status write_motion(const Clip& clip, const std::string& path, JobProgress* progress) {
  const std::string ext = file_extension(path);
  if (ext == ".bvh") return BvhWriter::write_file(clip, path, progress);
  if (ext == ".gltf" || ext == ".glb") return GltfWriter::write_file(clip, path, progress);
  return Error{path + ": unknown file type '" + ext + "' (expected .bvh, .gltf or .glb)"};
}

}  // namespace styleerd
