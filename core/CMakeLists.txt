# Kernel sources are embedded into the library so binaries run from anywhere; the
# embedding keeps each file's repository path so build logs name real files.
file(GLOB SEMSHADE_KERNEL_FILES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/kernels/*.cl ${CMAKE_SOURCE_DIR}/kernels/shared/*.h)
set(SEMSHADE_EMBEDDED_KERNELS ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_kernels.cpp)
add_custom_command(
  OUTPUT ${SEMSHADE_EMBEDDED_KERNELS}
  COMMAND ${CMAKE_COMMAND} -DSOURCE_ROOT=${CMAKE_SOURCE_DIR} -DOUTPUT=${SEMSHADE_EMBEDDED_KERNELS}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedKernels.cmake
  DEPENDS ${SEMSHADE_KERNEL_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedKernels.cmake
          ${CMAKE_CURRENT_SOURCE_DIR}/cmake/RawStringLiteral.cmake
  COMMENT "Embedding OpenCL kernel sources")
# builtin:hiv's plasma recipe, embedded the same way so the scene builds from any directory.
set(SEMSHADE_PLASMA_RECIPE ${CMAKE_CURRENT_SOURCE_DIR}/scene/recipes/blood-plasma.json)
set(SEMSHADE_EMBEDDED_RECIPE ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_plasma_recipe.cpp)
add_custom_command(
  OUTPUT ${SEMSHADE_EMBEDDED_RECIPE}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${SEMSHADE_PLASMA_RECIPE} -DNAME=core/scene/recipes/blood-plasma.json
          -DFUNCTION=builtinPlasmaRecipeText -DOUTPUT=${SEMSHADE_EMBEDDED_RECIPE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${SEMSHADE_PLASMA_RECIPE} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedText.cmake
          ${CMAKE_CURRENT_SOURCE_DIR}/cmake/RawStringLiteral.cmake
  COMMENT "Embedding the built-in plasma recipe")

add_library(semshade_core STATIC
  cl/CacheLocation.cpp
  cl/Context.cpp
  cl/Device.cpp
  cl/Error.cpp
  cl/KernelSources.cpp
  cl/ProgramCache.cpp
  io/AtomicFile.cpp
  io/OutputSet.cpp
  io/TemporaryFiles.cpp
  io/DidYouMean.cpp
  io/InstallPaths.cpp
  io/Image.cpp
  io/Resample.cpp
  io/InputFile.cpp
  io/Progress.cpp
  metrics/FeatureCongestion.cpp
  graph/FrameGraph.cpp
  passes/BilateralBlurPass.cpp
  passes/BouncePass.cpp
  passes/CompositePass.cpp
  passes/FrameInputs.cpp
  passes/LabelRegionsPass.cpp
  passes/GBufferPass.cpp
  passes/OcclusionPass.cpp
  passes/OutlinePass.cpp
  passes/ShadowMarchPass.cpp
  preset/ParameterRows.cpp
  preset/ParameterTable.cpp
  reference/Bvh.cpp
  reference/ReferenceTracer.cpp
  preset/Preset.cpp
  preset/PresetLibrary.cpp
  render/Camera.cpp
  render/Roofline.cpp
  render/Aovs.cpp
  render/FrameNodes.cpp
  render/Renderer.cpp
  scene/BuiltinScenes.cpp
  scene/CellpackRecipe.cpp
  scene/ColorSchemes.cpp
  scene/HivCapsid.cpp
  scene/HivScene.cpp
  scene/LodSpheres.cpp
  scene/MortonOrder.cpp
  scene/MultiscaleColors.cpp
  scene/Packer.cpp
  scene/Palettes.cpp
  scene/ProceduralMolecule.cpp
  scene/RecipeStandIns.cpp
  scene/RegionLevels.cpp
  scene/Scene.cpp
  scene/SceneFile.cpp
  scene/StructureImport.cpp
  scene/StructureSelections.cpp
  workspace/Autosave.cpp
  workspace/EditHistory.cpp
  workspace/FrameOutput.cpp
  workspace/PresetSearchPath.cpp
  workspace/PreviewPolicy.cpp
  workspace/SettingsDocument.cpp
  workspace/SettingsValidation.cpp
  workspace/Workspace.cpp
  ${SEMSHADE_EMBEDDED_KERNELS}
  ${SEMSHADE_EMBEDDED_RECIPE})
target_include_directories(semshade_core PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_SOURCE_DIR}/kernels)
target_compile_definitions(semshade_core PUBLIC CL_TARGET_OPENCL_VERSION=300 GLM_FORCE_XYZW_ONLY)
target_link_libraries(semshade_core PUBLIC OpenCL::OpenCL glm::glm nlohmann_json::nlohmann_json
  OpenImageIO::OpenImageIO Threads::Threads TBB::tbb)
# Structure import: gemmi is header-only in Debian 12 (gemmi-dev); its .gz reading uses zlib.
find_package(ZLIB REQUIRED)
target_link_libraries(semshade_core PUBLIC ZLIB::ZLIB)
