cmake_minimum_required(VERSION 3.25)
project(proxycook VERSION 0.1.0 LANGUAGES CXX)

# ---------------------------------------------------------------------------------------------------------------
# Options
option(PROXYCOOK_WERROR "Treat warnings in proxycook's own code as errors" ON)
option(PROXYCOOK_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(PROXYCOOK_TESTS "Build the test suite" ON)
option(PROXYCOOK_BENCH "Build the benchmark (needs qhull and Bullet)" OFF)
option(PROXYCOOK_FUZZ "Build libFuzzer targets (clang only)" OFF)
set(PROXYCOOK_CORPUS_DIR "${CMAKE_SOURCE_DIR}/../shared/corpus" CACHE PATH
    "Folder of third-party glTF models for corpus tests (env PROXYCOOK_CORPUS overrides it at run time)")
set(PROXYCOOK_SPECS_DIR "${CMAKE_SOURCE_DIR}/../shared/specs" CACHE PATH
    "Folder of the glTF core and physics-extension schemas for schema tests (env PROXYCOOK_SPECS overrides it)")
set(PROXYCOOK_NODE_MODULES "${CMAKE_SOURCE_DIR}/node_modules" CACHE PATH
    "node_modules holding gltf-validator and ajv (installed by tools/setup)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)  # CGAL is very slow without optimisation
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Determinism: no fused multiply-add contraction, no fast-math anywhere.
add_compile_options(-ffp-contract=off -fno-fast-math)
if(PROXYCOOK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

# ---------------------------------------------------------------------------------------------------------------
# Dependencies (Debian 12 packages; see README). OpenMesh must be found before CGAL, in CONFIG mode, because CGAL
# puts a broken FindOpenMesh.cmake on the module path.
find_package(OpenMesh CONFIG REQUIRED)
find_package(CGAL REQUIRED)
find_package(draco CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(Eigen3 CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(RE2 REQUIRED IMPORTED_TARGET re2)  # linear-time joint-name regexes (common/name_match)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)  # libcrypto's SHA-256 of each input (io/sha256)
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATHS /usr/include/stb REQUIRED)

set(PROXYCOOK_WARNINGS -Wall -Wextra -Wshadow -Wnon-virtual-dtor -Wpedantic
    # GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string at -O3 (GCC bug 105329).
    $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(PROXYCOOK_SANITIZE)
  # GCC 12 with -fsanitize raises false -Wmaybe-uninitialized inside libstdc++ (<regex>, std::function); the
  # Release tree keeps the warning.
  list(APPEND PROXYCOOK_WARNINGS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
endif()
if(PROXYCOOK_WERROR)
  list(APPEND PROXYCOOK_WARNINGS -Werror)
endif()
# Extra compile options for test, tool and generator code only (the product's src/ keeps the build type's flags).
# tools/test's sanitizer tree sets -O0: its test code mostly starts processes and compares results, and at -O0 it
# compiles ~2.5x faster under ASan while the library code it calls stays at -O1.
set(PROXYCOOK_TEST_CODE_OPTIONS "" CACHE STRING "Extra compile options for tests/, tools/ and fuzz/ code")
# tools/test builds its sanitizer tree as a unity build (CMAKE_UNITY_BUILD=ON): translation units of up to 8 files
# of one target, which parse the shared headers (CGAL, nlohmann, gtest) once. At -O0 the test code's compile is mostly
# parsing and it took a third of the time. File-scope names therefore stay unique within a target, those of
# anonymous namespaces included, unless the target opts out with UNITY_BUILD OFF.

# proxycook_stage(NAME DIR [DEPS...]): a static library of every .cpp in src/DIR.
function(proxycook_stage name dir)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/src/${dir}/*.cpp")
  list(FILTER sources EXCLUDE REGEX "/tinygltf_impl\\.cpp$")
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC "${CMAKE_SOURCE_DIR}/src")
  target_compile_options(${name} PRIVATE ${PROXYCOOK_WARNINGS})
  target_link_libraries(${name} PUBLIC ${ARGN})
endfunction()

# tinygltf's implementation, compiled by us with Draco (Debian's libtinygltf has none) and kept static. It is
# third-party code: built without our warning flags.
add_library(proxycook_tinygltf STATIC src/io/tinygltf_impl.cpp)
target_include_directories(proxycook_tinygltf SYSTEM PUBLIC "${TINYGLTF_INCLUDE_DIR}" "${STB_INCLUDE_DIR}")
target_compile_definitions(proxycook_tinygltf PUBLIC TINYGLTF_ENABLE_DRACO TINYGLTF_NO_STB_IMAGE
                                                     TINYGLTF_NO_STB_IMAGE_WRITE TINYGLTF_NO_EXTERNAL_IMAGE)
target_link_libraries(proxycook_tinygltf PUBLIC draco::draco nlohmann_json::nlohmann_json)

# OpenMesh's headers raise -Wmaybe-uninitialized at some optimisation levels (its Property.hh); only in the files
# that instantiate its meshes.
set_source_files_properties(src/export/mesh_writer.cpp PROPERTIES COMPILE_OPTIONS
                            "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")

proxycook_stage(proxycook_common common PRIVATE PkgConfig::RE2)
proxycook_stage(proxycook_io io proxycook_common PRIVATE proxycook_tinygltf draco::draco nlohmann_json::nlohmann_json
                OpenSSL::Crypto)
proxycook_stage(proxycook_skin skin proxycook_common proxycook_io)
proxycook_stage(proxycook_hull hull proxycook_common PRIVATE CGAL::CGAL)
proxycook_stage(proxycook_mass mass proxycook_common proxycook_hull PRIVATE Eigen3::Eigen)
proxycook_stage(proxycook_export export proxycook_common proxycook_hull proxycook_mass proxycook_io
                PRIVATE nlohmann_json::nlohmann_json OpenMeshCore)
proxycook_stage(proxycook_cook cook proxycook_io proxycook_skin proxycook_hull proxycook_mass proxycook_export
                Threads::Threads)
# Only version.cpp sees the version, so that a version bump recompiles one file.
set_source_files_properties(src/common/version.cpp PROPERTIES COMPILE_DEFINITIONS
                            PROXYCOOK_VERSION="${PROJECT_VERSION}")

file(GLOB cli_sources CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/src/cli/*.cpp")
add_executable(proxycook ${cli_sources})
target_compile_options(proxycook PRIVATE ${PROXYCOOK_WARNINGS})
target_link_libraries(proxycook PRIVATE proxycook_cook CLI11::CLI11 nlohmann_json::nlohmann_json)
set(proxycook_binary "$<TARGET_FILE:proxycook>")

# The glTF builder of the tests and the generators (tools/gltf_builder; GLB framing from io's gltf_container).
add_library(proxycook_gltf_builder STATIC tools/gltf_builder/gltf_builder.cpp)
target_include_directories(proxycook_gltf_builder PUBLIC "${CMAKE_SOURCE_DIR}/tools")
target_compile_options(proxycook_gltf_builder PRIVATE ${PROXYCOOK_WARNINGS} ${PROXYCOOK_TEST_CODE_OPTIONS})
target_link_libraries(proxycook_gltf_builder PUBLIC proxycook_io nlohmann_json::nlohmann_json)

# Test-data generator (writes testdata/; see tools/gen-testdata).
file(GLOB gen_sources CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/tools/gen_testdata/*.cpp")
add_executable(proxycook_gen_testdata ${gen_sources})
target_compile_options(proxycook_gen_testdata PRIVATE ${PROXYCOOK_WARNINGS} ${PROXYCOOK_TEST_CODE_OPTIONS})
target_link_libraries(proxycook_gen_testdata PRIVATE proxycook_common proxycook_gltf_builder)
# Each generator file names its own rig's joints (enum Joint, kMeshNode, ...) at file scope: never one unity TU.
set_target_properties(proxycook_gen_testdata PROPERTIES UNITY_BUILD OFF)

# Malformed-input generator (writes tests/bad/; see tools/gen-bad).
file(GLOB gen_bad_sources CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/tools/gen_bad/*.cpp")
add_executable(proxycook_gen_bad ${gen_bad_sources})
target_compile_options(proxycook_gen_bad PRIVATE ${PROXYCOOK_WARNINGS} ${PROXYCOOK_TEST_CODE_OPTIONS})
target_link_libraries(proxycook_gen_bad PRIVATE proxycook_common proxycook_gltf_builder)

# ---------------------------------------------------------------------------------------------------------------
if(PROXYCOOK_TESTS)
  find_package(GTest CONFIG REQUIRED)
  enable_testing()
  include(GoogleTest)
  # One test executable per folder of tests/: test_<folder>, linking the stage of the same name.
  set(test_support "${CMAKE_SOURCE_DIR}/tests/support")
  file(GLOB support_sources CONFIGURE_DEPENDS "${test_support}/*.cpp")
  add_library(proxycook_test_support STATIC ${support_sources})
  target_include_directories(proxycook_test_support PUBLIC "${CMAKE_SOURCE_DIR}/tests" "${CMAKE_SOURCE_DIR}/src")
  target_compile_options(proxycook_test_support PRIVATE ${PROXYCOOK_WARNINGS} ${PROXYCOOK_TEST_CODE_OPTIONS})
  target_link_libraries(proxycook_test_support PUBLIC proxycook_common proxycook_gltf_builder GTest::gtest
                        PRIVATE OpenSSL::Crypto)
  if(PROXYCOOK_SANITIZE)
    target_compile_definitions(proxycook_test_support PRIVATE PROXYCOOK_SANITIZED_TESTS)
  endif()
  target_compile_definitions(proxycook_test_support PUBLIC
      PROXYCOOK_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      PROXYCOOK_DEFAULT_CORPUS_DIR="${PROXYCOOK_CORPUS_DIR}"
      PROXYCOOK_DEFAULT_SPECS_DIR="${PROXYCOOK_SPECS_DIR}"
      PROXYCOOK_NODE_MODULES="${PROXYCOOK_NODE_MODULES}"
      PROXYCOOK_BINARY="${proxycook_binary}"
      PROXYCOOK_BINARY_DIR="${CMAKE_BINARY_DIR}")

  foreach(stage common io skin hull mass export cook cli bad)
    file(GLOB test_sources CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/tests/${stage}/*.cpp")
    add_executable(test_${stage} ${test_sources})
    # The hull tests compare against brute-force references computed in the test code itself (every point against
    # every plane, dense sampling): at -O0 they ran 2-5x longer than they save in compile time, so they keep the
    # build type's flags.
    if(stage STREQUAL "hull")
      target_compile_options(test_${stage} PRIVATE ${PROXYCOOK_WARNINGS})
    else()
      target_compile_options(test_${stage} PRIVATE ${PROXYCOOK_WARNINGS} ${PROXYCOOK_TEST_CODE_OPTIONS})
    endif()
    target_link_libraries(test_${stage} PRIVATE proxycook_test_support GTest::gtest_main
                          nlohmann_json::nlohmann_json)
    if(NOT stage STREQUAL "cli" AND NOT stage STREQUAL "bad")
      target_link_libraries(test_${stage} PRIVATE proxycook_${stage})
    else()
      target_link_libraries(test_${stage} PRIVATE proxycook_cook)
    endif()
    # Tests that run the binary or the generators need them built first.
    if(stage MATCHES "^(cli|bad|cook)$")
      add_dependencies(test_${stage} proxycook proxycook_gen_testdata proxycook_gen_bad)
    endif()
    gtest_discover_tests(test_${stage} DISCOVERY_MODE PRE_TEST
                         PROPERTIES ENVIRONMENT "PROXYCOOK_BINARY_DIR=${CMAKE_BINARY_DIR}")
  endforeach()
  # The case list comes from the manifest: re-discover the tests when tools/gen-bad rewrites it.
  set_property(SOURCE tests/bad/bad_input_test.cpp APPEND PROPERTY OBJECT_DEPENDS
               "${CMAKE_SOURCE_DIR}/tests/bad/cases.json")
  target_link_libraries(test_io PRIVATE proxycook_tinygltf draco::draco)
  target_link_libraries(test_hull PRIVATE CGAL::CGAL)  # CGAL's convex_hull_3 is the test's reference
endif()

if(PROXYCOOK_BENCH AND EXISTS "${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()

if(PROXYCOOK_FUZZ AND EXISTS "${CMAKE_SOURCE_DIR}/fuzz/CMakeLists.txt")
  add_subdirectory(fuzz)
endif()
