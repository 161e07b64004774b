# libFuzzer targets (README "Bad input and fuzzing"): clang with -fsanitize=fuzzer (Debian
# libclang-rt-14-dev), AddressSanitizer and UndefinedBehaviorSanitizer; the default build never
# comes here. Build only these: cmake --build build-fuzz --target semshade_fuzz.
#
# One library holds the code every target links: the readers under test (loaders, image reading
# and the clutter measure, scene specs, the CLI's subcommands) instrumented, and the rest of
# semshade_core, which the CLI's subcommands reference but nothing fuzzed runs (renderer, passes,
# OpenCL), compiled at -O0 without instrumentation because only its build time matters here.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SEMSHADE_FUZZ needs clang (libFuzzer): cmake -DCMAKE_CXX_COMPILER=clang++-14 -DSEMSHADE_FUZZ=ON")
endif()
find_package(ZLIB REQUIRED)
# UBSan recovers, so UBSAN_OPTIONS=halt_on_error=1 stops on our code while a suppressions file can
# name findings inside gemmi's headers (not ours to fix).
set(SEMSHADE_FUZZ_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer)
# Build time is most of a CI fuzz run (CLI11's templates under ASan take a minute a file at -O2):
# fuzzed code at -O1 with line tables (enough for symbolised reports), the rest at -O0 without
# debug information. Configure with CMAKE_BUILD_TYPE=Debug so asserts stay on.
set(SEMSHADE_FUZZED_OPTIONS ${SEMSHADE_FUZZ_FLAGS} -fsanitize=fuzzer-no-link -O1 -gline-tables-only)

set(core ${CMAKE_SOURCE_DIR}/core)
set(SEMSHADE_FUZZED_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/LoaderFuzz.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/FrontEndFuzz.cpp
  ${core}/io/AtomicFile.cpp
  ${core}/io/DidYouMean.cpp
  ${core}/io/Image.cpp
  ${core}/io/InputFile.cpp
  ${core}/metrics/FeatureCongestion.cpp
  ${core}/preset/ParameterTable.cpp
  ${core}/preset/Preset.cpp
  ${core}/scene/BuiltinScenes.cpp
  ${core}/scene/CellpackRecipe.cpp
  ${core}/scene/HivCapsid.cpp
  ${core}/scene/HivScene.cpp
  ${core}/scene/Packer.cpp
  ${core}/scene/ProceduralMolecule.cpp
  ${core}/scene/RecipeStandIns.cpp
  ${core}/scene/Scene.cpp
  ${core}/scene/SceneFile.cpp
  ${core}/scene/StructureImport.cpp)
get_target_property(cli_sources semshade_cli SOURCES)
list(APPEND SEMSHADE_FUZZED_SOURCES ${cli_sources})

# The rest of semshade_core, whatever it lists now, and its embedded kernels generated here.
get_target_property(core_sources semshade_core SOURCES)
set(SEMSHADE_UNFUZZED_SOURCES)
foreach(f ${core_sources})
  if(f MATCHES "embedded_(kernels|plasma_recipe)\\.cpp$")
    continue()
  endif()
  if(NOT IS_ABSOLUTE ${f})
    set(f ${core}/${f})
  endif()
  list(FIND SEMSHADE_FUZZED_SOURCES ${f} fuzzed)
  if(fuzzed EQUAL -1)
    list(APPEND SEMSHADE_UNFUZZED_SOURCES ${f})
  endif()
endforeach()
file(GLOB kernel_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/kernels/*.cl ${CMAKE_SOURCE_DIR}/kernels/shared/*.h)
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_kernels.cpp)
add_custom_command(
  OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} -DSOURCE_ROOT=${CMAKE_SOURCE_DIR} -DOUTPUT=${embedded} -P ${core}/cmake/EmbedKernels.cmake
  DEPENDS ${kernel_files} ${core}/cmake/EmbedKernels.cmake
  COMMENT "Embedding OpenCL kernel sources (fuzz build)")
list(APPEND SEMSHADE_UNFUZZED_SOURCES ${embedded})
set(embedded_recipe ${CMAKE_CURRENT_BINARY_DIR}/embedded_plasma_recipe.cpp)
add_custom_command(
  OUTPUT ${embedded_recipe}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${core}/scene/recipes/blood-plasma.json -DNAME=core/scene/recipes/blood-plasma.json
          -DFUNCTION=builtinPlasmaRecipeText -DOUTPUT=${embedded_recipe} -P ${core}/cmake/EmbedText.cmake
  DEPENDS ${core}/scene/recipes/blood-plasma.json ${core}/cmake/EmbedText.cmake
  COMMENT "Embedding the built-in plasma recipe (fuzz build)")
list(APPEND SEMSHADE_UNFUZZED_SOURCES ${embedded_recipe})

add_library(semshade_fuzz_code STATIC ${SEMSHADE_FUZZED_SOURCES} ${SEMSHADE_UNFUZZED_SOURCES})
set_source_files_properties(${SEMSHADE_FUZZED_SOURCES} PROPERTIES COMPILE_OPTIONS "${SEMSHADE_FUZZED_OPTIONS}")
set_source_files_properties(${SEMSHADE_UNFUZZED_SOURCES} PROPERTIES COMPILE_OPTIONS "-O0;-g0")
# gemmi 0.5.7's cifdoc.hpp keeps a std::vector of a then-incomplete type, which clang 14 with
# libstdc++ 12 refuses in C++20 (constexpr vector); that file is valid C++17 and compiles so.
set_property(SOURCE ${core}/scene/StructureImport.cpp APPEND PROPERTY COMPILE_OPTIONS -std=c++17)
target_include_directories(semshade_fuzz_code PUBLIC ${core} ${CMAKE_SOURCE_DIR}/kernels ${CMAKE_SOURCE_DIR}/app/cli
  ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(semshade_fuzz_code PUBLIC CL_TARGET_OPENCL_VERSION=300 GLM_FORCE_XYZW_ONLY
  $<TARGET_PROPERTY:semshade_cli,COMPILE_DEFINITIONS>)
target_link_options(semshade_fuzz_code PUBLIC ${SEMSHADE_FUZZ_FLAGS})
target_link_libraries(semshade_fuzz_code PUBLIC OpenCL::OpenCL glm::glm nlohmann_json::nlohmann_json
  OpenImageIO::OpenImageIO Threads::Threads TBB::tbb ZLIB::ZLIB CLI11::CLI11)

add_custom_target(semshade_fuzz)
foreach(target Preset Scene Recipe Pdb Mmcif Image SceneSpec Cli)
  string(TOLOWER ${target} name)
  add_executable(fuzz_${name} fuzz_target.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE SEMSHADE_FUZZ_TARGET=${target})
  target_compile_options(fuzz_${name} PRIVATE ${SEMSHADE_FUZZ_FLAGS} -fsanitize=fuzzer -O1 -gline-tables-only)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE semshade_fuzz_code)
  add_dependencies(semshade_fuzz fuzz_${name})
endforeach()
