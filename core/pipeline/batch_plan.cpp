#include "core/pipeline/batch_plan.h"

#include <algorithm>
#include <filesystem>
#include <map>

#include "core/io/motion_file.h"
#include "core/motion/lower_case.h"

namespace styleerd {

namespace fs = std::filesystem;

namespace {

// The same file however it was named (relative, through links); the path itself when it
// cannot be resolved.
std::string identity(const fs::path& p) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(p, ec);
  return (ec ? p.lexically_normal() : canonical).string();
}

bool climbs_out(const fs::path& relative) {
  return std::any_of(relative.begin(), relative.end(), [](const fs::path& c) { return c == ".."; });
}

std::string without_extension(const fs::path& relative) {
  return (relative.parent_path() / relative.stem()).generic_string();
}

}  // namespace

Result<std::string> parse_motion_extension(const std::string& value) {
  std::string ext = lower_case(value);
  if (!ext.empty() && ext[0] != '.') ext = "." + ext;
  if (ext == ".bvh" || ext == ".gltf" || ext == ".glb") return ext;
  return Error{"'" + value + "' is not a motion format (bvh, gltf or glb)"};
}

Result<std::vector<BatchSource>> expand_batch_inputs(const std::vector<std::string>& args,
                                                     bool recursive) {
  std::vector<BatchSource> sources;
  std::map<std::string, std::string> seen;  // identity -> as first named
  auto add = [&](const fs::path& file, const fs::path& relative) -> Status {
    const std::string id = identity(file);
    if (auto it = seen.find(id); it != seen.end()) {
      return Error{file.string() + " is given twice" +
                   (it->second == file.string() ? "" : " (also as " + it->second + ")")};
    }
    seen.emplace(id, file.string());
    sources.push_back({file.string(), without_extension(relative), file_extension(file.string())});
    return Status::Ok();
  };
  for (const std::string& arg : args) {
    std::error_code ec;
    const fs::file_status status = fs::status(arg, ec);
    if (ec || !fs::exists(status)) return Error{arg + ": no such file or folder"};
    if (fs::is_directory(status)) {
      std::vector<fs::path> files;
      auto consider = [&](const fs::directory_entry& e) {
        std::error_code e2;
        if (e.is_regular_file(e2) && is_motion_file(e.path().string())) files.push_back(e.path());
      };
      if (recursive) {
        for (auto it = fs::recursive_directory_iterator(
                 arg, fs::directory_options::skip_permission_denied, ec);
             !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
          consider(*it);
      } else {
        for (auto it = fs::directory_iterator(arg, ec); !ec && it != fs::directory_iterator();
             it.increment(ec))
          consider(*it);
      }
      if (ec) return Error{arg + ": cannot list the folder: " + ec.message()};
      if (files.empty()) {
        return Error{arg + ": no .bvh, .gltf or .glb file in the folder" +
                     std::string(recursive ? " or below it" : " (--recursive reads subfolders)")};
      }
      std::sort(files.begin(), files.end());
      for (const fs::path& f : files) {
        if (Status s = add(f, f.lexically_relative(arg)); !s) return Error{s.error()};
      }
    } else if (!fs::is_regular_file(status)) {
      return Error{arg + ": not a regular file"};
    } else if (!is_motion_file(arg)) {
      return Error{arg + ": not a motion file (expected .bvh, .gltf or .glb)"};
    } else if (Status s = add(arg, fs::path(arg).filename()); !s) {
      return Error{s.error()};
    }
  }
  return sources;
}

Result<std::vector<BatchItem>> plan_batch_outputs(const std::vector<BatchSource>& sources,
                                                  const std::string& out_dir,
                                                  const std::string& extension) {
  if (out_dir.empty()) return Error{"no output folder given"};
  std::error_code ec;
  if (fs::exists(out_dir, ec) && !fs::is_directory(out_dir, ec)) {
    return Error{out_dir + ": exists and is not a folder (a batch writes into a folder)"};
  }
  if (!fs::exists(out_dir, ec) && is_motion_file(out_dir)) {
    return Error{out_dir + ": names a motion file, not a folder (a batch writes into a folder)"};
  }
  if (!extension.empty() && !parse_motion_extension(extension)) {
    return Error{parse_motion_extension(extension).error()};
  }
  std::map<std::string, std::string> inputs;  // identity -> input path
  for (const BatchSource& s : sources) {
    if (!s.path.empty()) inputs.emplace(identity(s.path), s.path);
  }
  std::vector<BatchItem> items;
  std::map<std::string, std::string> outputs;  // identity -> the input writing it
  for (const BatchSource& s : sources) {
    const std::string& name = s.path.empty() ? s.relative : s.path;
    const std::string ext = extension.empty() ? s.extension : *parse_motion_extension(extension);
    if (!is_motion_file("x" + ext)) {
      return Error{name + ": no output format (expected .bvh, .gltf or .glb; choose one)"};
    }
    if (s.relative.empty() || fs::path(s.relative).is_absolute() || climbs_out(s.relative)) {
      return Error{name + ": no usable output name ('" + s.relative + "')"};
    }
    const fs::path output = fs::path(out_dir) / (s.relative + ext);
    const std::string id = identity(output);
    if (auto it = inputs.find(id); it != inputs.end()) {
      return Error{name + ": its output " + output.string() + " is the input " + it->second +
                   " (choose another output folder or format)"};
    }
    if (auto it = outputs.find(id); it != outputs.end()) {
      return Error{it->second + " and " + name + " would both write " + output.string() +
                   " (rename one, or stylize them into different folders)"};
    }
    outputs.emplace(id, name);
    items.push_back({s.path, output.string()});
  }
  return items;
}

}  // namespace styleerd
