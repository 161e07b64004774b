# Front ends: the semshade CLI (app/cli) always; the studio (app/studio) as described below.
add_subdirectory(cli)

# semshade-studio needs Dear ImGui (Debian's libimgui-dev), GLFW and OpenGL; without them the
# rest of semshade still builds (the studio's UI-free logic and its tests included).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(SEMSHADE_IMGUI_PROBE QUIET imgui)
endif()
find_package(glfw3 QUIET)
find_package(OpenGL QUIET)
if(SEMSHADE_IMGUI_PROBE_FOUND AND glfw3_FOUND AND OpenGL_FOUND)
  include(${CMAKE_SOURCE_DIR}/third_party/ImGui.cmake)
  set(SEMSHADE_BUILD_STUDIO ON)
else()
  message(STATUS "semshade-studio not built: needs libimgui-dev, libglfw3-dev and OpenGL (libgl-dev)")
  set(SEMSHADE_BUILD_STUDIO OFF)
endif()
set(SEMSHADE_BUILD_STUDIO ${SEMSHADE_BUILD_STUDIO} PARENT_SCOPE)
add_subdirectory(studio)
