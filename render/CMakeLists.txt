# styleerd_render: the editor work defines it here (OpenGL draws of core data, no ImGui).
