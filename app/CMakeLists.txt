add_subdirectory(cli)
if(STYLEERD_BUILD_STUDIO)
  add_subdirectory(studio)
endif()
