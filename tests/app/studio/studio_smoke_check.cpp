// Checks what a scripted editor run left behind (studio_smoke_test.sh):
//   --status FILE        the editor's status JSON (viewport rectangles, model, reference)
//   --screenshot FILE    a PNG of the window: each viewport must show a character, found by
//                        pixel statistics (saturated pixels: the characters are coloured,
//                        the floor and background grey), not by comparing to a golden image
//   --motion FILE        an exported clip that must load again (repeatable)
//   --frames DIR FORMAT N  N exported frames (png or exr) that must be complete files
//   --mesh MESH BONES BOTH three screenshots of a skinned character drawn as its mesh, as
//                        bones only and as both: in the Input viewport the mesh must cover
//                        clearly more pixels than the bones (they differ over > 1% of it), the
//                        bones must show over the mesh, and the status must count mesh
//                        triangles drawn
// Prints what it measured; exit 1 on the first failed check.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <stb/stb_image.h>
#include <nlohmann/json.hpp>

#include "core/io/atomic_file.h"
#include "core/io/motion_file.h"

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++failures;
}

// Pixels of a character: strongly coloured (max - min channel > 60) and not dark. ImGui's
// label boxes are excluded by skipping the top 30 pixels of each viewport.
long count_character_pixels(const unsigned char* rgb, int width, int x0, int y0, int w, int h) {
  long n = 0;
  for (int y = y0 + 30; y < y0 + h; ++y) {
    for (int x = x0; x < x0 + w; ++x) {
      const unsigned char* p = rgb + 3 * (static_cast<long>(y) * width + x);
      const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
      if (hi - lo > 60 && hi > 90) ++n;
    }
  }
  return n;
}

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
};

bool load_rgb(const std::string& path, Image& out) {
  int channels = 0;
  unsigned char* px = stbi_load(path.c_str(), &out.width, &out.height, &channels, 3);
  if (!px) return false;
  out.rgb.assign(px, px + static_cast<size_t>(out.width) * out.height * 3);
  stbi_image_free(px);
  return true;
}

// Share of the rectangle's pixels (below the label strip) whose colours differ clearly.
double differing_share(const Image& a, const Image& b, int x0, int y0, int w, int h) {
  long n = 0, total = 0;
  for (int y = y0 + 30; y < y0 + h; ++y) {
    for (int x = x0; x < x0 + w; ++x) {
      const size_t i = 3 * (static_cast<size_t>(y) * a.width + x);
      const int d = std::abs(a.rgb[i] - b.rgb[i]) + std::abs(a.rgb[i + 1] - b.rgb[i + 1]) +
                    std::abs(a.rgb[i + 2] - b.rgb[i + 2]);
      if (d > 60) ++n;
      ++total;
    }
  }
  return total > 0 ? static_cast<double>(n) / total : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string status_path, screenshot_path, frames_dir, frames_format;
  int frames_expected = 0;
  std::vector<std::string> motions;
  std::string mesh_paths[3];
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--status" && i + 1 < argc) {
      status_path = argv[++i];
    } else if (a == "--screenshot" && i + 1 < argc) {
      screenshot_path = argv[++i];
    } else if (a == "--motion" && i + 1 < argc) {
      motions.emplace_back(argv[++i]);
    } else if (a == "--mesh" && i + 3 < argc) {
      for (std::string& m : mesh_paths) m = argv[++i];
    } else if (a == "--frames" && i + 3 < argc) {
      frames_dir = argv[++i];
      frames_format = argv[++i];
      frames_expected = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "studio_smoke_check: bad argument '%s'\n", a.c_str());
      return 2;
    }
  }
  nlohmann::json status;
  if (!status_path.empty()) {
    styleerd::Result<std::string> text = styleerd::read_file_bytes(status_path);
    check(text.ok(), "status file " + status_path + " readable");
    if (!text) return 1;
    status = nlohmann::json::parse(*text, nullptr, false);
    check(!status.is_discarded() && status.contains("viewports"), "status file is JSON");
    if (status.is_discarded()) return 1;
    check(status.value("script_failures", 1) == 0, "the script ran without failures");
    check(status.value("input_frames", 0) >= 2, "an input clip is loaded");
  }
  if (!screenshot_path.empty()) {
    int width = 0, height = 0, channels = 0;
    unsigned char* rgb = stbi_load(screenshot_path.c_str(), &width, &height, &channels, 3);
    check(rgb != nullptr, "screenshot " + screenshot_path + " loads");
    if (!rgb) return 1;
    check(width == 1280 && height == 800, "screenshot is 1280x800 (got " + std::to_string(width) +
                                              "x" + std::to_string(height) + ")");
    const bool model = status.value("model_loaded", false);
    const bool reference = !status.value("reference", std::string()).empty();
    const char* names[3] = {"Input", "Stylized", "Reference"};
    const bool expected[3] = {true, model, reference};
    for (int i = 0; i < 3 && i < static_cast<int>(status["viewports"].size()); ++i) {
      const auto& r = status["viewports"][i];
      const int x = r[0], y = r[1], w = r[2], h = r[3];
      if (x < 0 || y < 0 || x + w > width || y + h > height) {
        check(false, std::string(names[i]) + " viewport lies inside the screenshot");
        continue;
      }
      const long n = count_character_pixels(rgb, width, x, y, w, h);
      const double share = static_cast<double>(n) / (static_cast<double>(w) * h);
      const std::string what = std::string(names[i]) + " viewport: " + std::to_string(n) +
                               " character pixels (" + std::to_string(100.0 * share) + "%)";
      if (!expected[i]) {
        std::printf("skip: %s (no %s in this run)\n", what.c_str(),
                    i == 1 ? "model" : "reference library");
        continue;
      }
      // A standing character in a 315x611 viewport covers a few percent of it; a viewport
      // filled with colour would mean a broken camera or a giant bone.
      check(share > 0.005 && share < 0.5, what);
    }
    stbi_image_free(rgb);
  }
  if (!mesh_paths[0].empty()) {
    Image mesh, bones, both;
    const bool loaded = load_rgb(mesh_paths[0], mesh) && load_rgb(mesh_paths[1], bones) &&
                        load_rgb(mesh_paths[2], both);
    check(loaded, "the mesh screenshots load");
    if (!loaded || status["viewports"].empty()) return 1;
    const auto& r = status["viewports"][0];
    const int x = r[0], y = r[1], w = r[2], h = r[3];
    const bool fits = mesh.width == bones.width && mesh.width == both.width &&
                      mesh.height == bones.height && mesh.height == both.height && x >= 0 &&
                      y >= 0 && x + w <= mesh.width && y + h <= mesh.height;
    check(fits, "the mesh screenshots have one size and hold the Input viewport");
    if (!fits) return 1;
    const long long triangles = status.value("input_mesh_triangles", 0LL);
    check(triangles > 0,
          "the input has a skinned mesh (" + std::to_string(triangles) + " triangles)");
    const long long drawn = status.value("mesh_triangles_drawn", 0LL);
    check(drawn >= triangles && triangles > 0,
          "its triangles were drawn in the last frame (" + std::to_string(drawn) + ")");
    const double mesh_vs_bones = differing_share(mesh, bones, x, y, w, h);
    check(mesh_vs_bones > 0.01, "Input viewport: mesh and bones differ over " +
                                    std::to_string(100.0 * mesh_vs_bones) + "% of it (> 1%)");
    const double bones_over = differing_share(mesh, both, x, y, w, h);
    check(bones_over > 0.001 && bones_over < mesh_vs_bones,
          "Input viewport: the bones over the mesh change " + std::to_string(100.0 * bones_over) +
              "% of it (some, less than the mesh itself)");
  }
  for (const std::string& path : motions) {
    styleerd::Result<styleerd::Clip> clip = styleerd::read_motion(path);
    check(clip.ok(), "exported " + path + " loads again" + (clip ? "" : ": " + clip.error()));
    if (clip) {
      check(clip->num_frames() >= 2 && clip->validate().empty(),
            path + ": " + std::to_string(clip->num_frames()) + " valid frames");
    }
  }
  if (!frames_dir.empty()) {
    namespace fs = std::filesystem;
    int count = 0, bad = 0, partial = 0;
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(frames_dir, ec)) {
      const std::string name = e.path().filename().string();
      if (name.find(".partial") != std::string::npos || name.find(".tmp") != std::string::npos) {
        ++partial;
        continue;
      }
      if (e.path().extension() != "." + frames_format) continue;
      ++count;
      if (frames_format == "png") {
        int w = 0, h = 0, c = 0;
        unsigned char* px = stbi_load(e.path().c_str(), &w, &h, &c, 4);
        if (!px || w < 64 || h < 64) ++bad;
        stbi_image_free(px);
      } else {
        // OpenEXR magic number 20000630 (little endian 76 2f 31 01).
        styleerd::Result<std::string> bytes = styleerd::read_file_bytes(e.path().string());
        if (!bytes || bytes->size() < 1000 || static_cast<unsigned char>((*bytes)[0]) != 0x76 ||
            static_cast<unsigned char>((*bytes)[1]) != 0x2f ||
            static_cast<unsigned char>((*bytes)[2]) != 0x31 ||
            static_cast<unsigned char>((*bytes)[3]) != 0x01 ||
            bytes->find("Z") == std::string::npos) {
          ++bad;
        }
      }
    }
    const int expected = frames_expected;
    check(count == expected, frames_dir + ": " + std::to_string(count) + " " + frames_format +
                                 " frames (expected " + std::to_string(expected) + ")");
    check(bad == 0, frames_dir + ": every frame is a complete " + frames_format + " file");
    check(partial == 0, frames_dir + ": no partial files left behind");
  }
  std::printf("%s\n", failures == 0 ? "all checks passed" : "some checks FAILED");
  return failures == 0 ? 0 : 1;
}
