// styleerd-studio: creates the window and runs the loop in the order of Dear ImGui's
// example_glfw_opengl3: poll, new frame, panels, render, swap. Everything else is the
// Editor's (editor.h) and the panels' (panels/panels.h).
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "app/flags/flags.h"
#include "app/studio/editor.h"
#include "app/studio/panels/panels.h"
#include "render/gl.h"

namespace {

// The editor's flags, once each: CLI11 generates --help and refuses a bad value (exit 2).
void declare_flags(CLI::App& app, styleerd::studio::EditorOptions& options, double& max_fps) {
  app.add_option("FILE", options.files,
                 "motion files to open (.bvh, .gltf, .glb); none: the demo walk");
  app.add_option("--script", options.script_path,
                 "drive the editor with a script (see app/studio/script.h), then quit")
      ->type_name("FILE");
  app.add_option("--model", options.model_path,
                 "the model to load instead of $STYLEERD_MODEL or\n"
                 "assets/models/styleerd_default.model")
      ->type_name("FILE");
  app.add_option("--status", options.status_path,
                 "write a JSON status (layout, model, counts) when quitting")
      ->type_name("FILE");
  app.add_option("--max-fps", max_fps,
                 "render at most N frames a second (for long scripted runs, which\n"
                 "otherwise render as fast as they can)")
      ->type_name("N")
      ->check(styleerd::flags::number_in({1, 1000}));
}

void on_drop(GLFWwindow* window, int count, const char** paths) {
  auto* editor = static_cast<styleerd::studio::Editor*>(glfwGetWindowUserPointer(window));
  editor->drop_files(std::vector<std::string>(paths, paths + count));
}

// Ctrl+C or a kill from the terminal closes the window normally, so settings are saved.
volatile std::sig_atomic_t g_stop_requested = 0;
void on_stop_signal(int) { g_stop_requested = 1; }

void on_glfw_error(int code, const char* description) {
  std::fprintf(stderr, "styleerd-studio: GLFW error %d: %s\n", code, description);
}

}  // namespace

int main(int argc, char** argv) {
  styleerd::studio::EditorOptions options;
  options.executable_path = argv[0];
  double max_fps = 0.0;  // 0: no cap
  CLI::App app{"The StyleERD Studio animation editor.", "styleerd-studio"};
  styleerd::flags::use_house_style(app);
  declare_flags(app, options, max_fps);
  if (const int code = styleerd::flags::parse(app, std::vector<std::string>(argv + 1, argv + argc));
      code >= 0) {
    return code;
  }

  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) {
    std::fprintf(stderr, "styleerd-studio: cannot initialise GLFW (no display?)\n");
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  // No multisampling: on software GL (Mesa llvmpipe under Xvfb) it costs more than the whole
  // scene; capsules shaded per pixel read well without it.
  glfwWindowHint(GLFW_SAMPLES, 0);
  // A script's screenshots must have the documented size whatever the saved layout says.
  GLFWwindow* window = glfwCreateWindow(1280, 800, "StyleERD Studio", nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "styleerd-studio: cannot create an OpenGL 3.3 core window\n");
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  // Scripts render as fast as they can; interactive use follows the display.
  glfwSwapInterval(options.script_path.empty() ? 1 : 0);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  const std::string ini_dir = styleerd::studio::config_dir();
  static std::string ini_path;  // ImGui keeps the pointer
  if (!ini_dir.empty()) {
    ini_path = ini_dir + "/imgui.ini";
    io.IniFilename = ini_path.c_str();
  }
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  styleerd::studio::Editor editor;
  glfwSetWindowUserPointer(window, &editor);
  glfwSetDropCallback(window, on_drop);
  if (styleerd::Status s = editor.init(options); !s) {
    std::fprintf(stderr, "styleerd-studio: %s\n", s.error().c_str());
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window);
    glfwTerminate();
    return 1;
  }
  if (options.script_path.empty()) {
    const auto& s = editor.state().settings;
    glfwSetWindowSize(window, s.window_width, s.window_height);
  }

  auto last = std::chrono::steady_clock::now();
  // With --max-fps each frame starts no earlier than one period after the one before.
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(max_fps > 0.0 ? 1.0 / max_fps : 0.0));
  auto next_frame = last;
  while (!glfwWindowShouldClose(window) && !editor.should_quit() && !g_stop_requested) {
    if (max_fps > 0.0) {
      std::this_thread::sleep_until(next_frame);
      next_frame = std::max(next_frame + period, std::chrono::steady_clock::now());
    }
    glfwPollEvents();
    const auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    last = now;
    editor.begin_frame(dt);

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    styleerd::studio::draw_panels(editor.state());
    editor.process_requests();
    if (auto& r = editor.state().requests; r.window_width > 0 && r.window_height > 0) {
      glfwSetWindowSize(window, r.window_width, r.window_height);
      r.window_width = r.window_height = 0;
    }
    ImGui::Render();

    int fb_width = 0, fb_height = 0, win_width = 0, win_height = 0;
    glfwGetFramebufferSize(window, &fb_width, &fb_height);
    glfwGetWindowSize(window, &win_width, &win_height);
    const float scale = win_width > 0 ? static_cast<float>(fb_width) / win_width : 1.0f;
    editor.render_viewports(fb_width, fb_height, scale);
    if (editor.profiling()) {
      glFinish();
      const auto start = std::chrono::steady_clock::now();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      glFinish();
      editor.add_imgui_ms(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count());
    } else {
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    }
    editor.end_frame(fb_width, fb_height, scale);
    glfwSwapBuffers(window);
  }

  int win_width = 0, win_height = 0;
  glfwGetWindowSize(window, &win_width, &win_height);
  editor.shutdown(win_width, win_height);
  const int code = editor.exit_code();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return code;
}
