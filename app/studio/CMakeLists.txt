# The studio's UI-free logic (camera math, region flags, buffer display, the render worker
# thread) is a library of its own so GoogleTest covers it without a window; the executable needs Dear
# ImGui, GLFW and OpenGL and is built only when they are found (see app/CMakeLists.txt).
add_library(semshade_studio_logic STATIC
  AovDisplay.cpp
  Bookmarks.cpp
  CameraController.cpp
  RegionFlags.cpp
  RenderWorker.cpp)
target_include_directories(semshade_studio_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(semshade_studio_logic PUBLIC semshade_core)

if(SEMSHADE_BUILD_STUDIO)
  add_executable(semshade-studio
    main.cpp
    StudioApp.cpp
    StudioLayout.cpp
    StudioWindow.cpp
    GlTexture.cpp
    ViewportPanel.cpp
    ThresholdBar.cpp
    HierarchyPanel.cpp
    ParametersPanel.cpp
    InspectorPanel.cpp
    ExportPanel.cpp
    PresetsPanel.cpp
    ViewsPanel.cpp
    ScenePanel.cpp
    TimingPanel.cpp)
  target_link_libraries(semshade-studio PRIVATE semshade_studio_logic PkgConfig::IMGUI glfw OpenGL::GL CLI11::CLI11)
  target_include_directories(semshade-studio PRIVATE /usr/include/imgui/backends)
  install(TARGETS semshade-studio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
