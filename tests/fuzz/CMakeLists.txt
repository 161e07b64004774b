# libFuzzer targets for the loaders (README "Bad input and fuzzing"): clang with -fsanitize=fuzzer (Debian
# libclang-rt-14-dev), AddressSanitizer and UndefinedBehaviorSanitizer. Only the loader sources
# are instrumented, in their own library; the default build never comes here.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SEMSHADE_FUZZ needs clang (libFuzzer): cmake -DCMAKE_CXX_COMPILER=clang++-14 -DSEMSHADE_FUZZ=ON")
endif()
find_package(ZLIB REQUIRED)
# UBSan recovers, so UBSAN_OPTIONS=halt_on_error=1 stops on our code while a suppressions file can
# name findings inside gemmi's headers (not ours to fix).
set(SEMSHADE_FUZZ_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -g)
add_library(semshade_loaders_fuzz STATIC
  LoaderFuzz.cpp
  ${CMAKE_SOURCE_DIR}/core/io/AtomicFile.cpp
  ${CMAKE_SOURCE_DIR}/core/preset/ParameterTable.cpp
  ${CMAKE_SOURCE_DIR}/core/preset/Preset.cpp
  ${CMAKE_SOURCE_DIR}/core/scene/BuiltinScenes.cpp
  ${CMAKE_SOURCE_DIR}/core/scene/CellpackRecipe.cpp
  ${CMAKE_SOURCE_DIR}/core/scene/HivScene.cpp
  ${CMAKE_SOURCE_DIR}/core/scene/Packer.cpp
  ${CMAKE_SOURCE_DIR}/core/scene/ProceduralMolecule.cpp
  ${CMAKE_SOURCE_DIR}/core/scene/Scene.cpp
  ${CMAKE_SOURCE_DIR}/core/scene/SceneFile.cpp
  ${CMAKE_SOURCE_DIR}/core/scene/StructureImport.cpp)
# gemmi 0.5.7's cifdoc.hpp keeps a std::vector of a then-incomplete type, which clang 14 with
# libstdc++ 12 refuses in C++20 (constexpr vector); that file is valid C++17 and compiles so.
set_source_files_properties(${CMAKE_SOURCE_DIR}/core/scene/StructureImport.cpp PROPERTIES COMPILE_OPTIONS -std=c++17)
target_include_directories(semshade_loaders_fuzz PUBLIC ${CMAKE_SOURCE_DIR}/core ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(semshade_loaders_fuzz PUBLIC GLM_FORCE_XYZW_ONLY)
target_compile_options(semshade_loaders_fuzz PUBLIC ${SEMSHADE_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
target_link_options(semshade_loaders_fuzz PUBLIC ${SEMSHADE_FUZZ_FLAGS})
target_link_libraries(semshade_loaders_fuzz PUBLIC glm::glm nlohmann_json::nlohmann_json ZLIB::ZLIB)

add_custom_target(semshade_fuzz)
foreach(target Preset Scene Recipe Pdb Mmcif)
  string(TOLOWER ${target} name)
  add_executable(fuzz_${name} fuzz_target.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE SEMSHADE_FUZZ_TARGET=${target})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE semshade_loaders_fuzz)
  add_dependencies(semshade_fuzz fuzz_${name})
endforeach()
