# libFuzzer targets (PROXYCOOK_FUZZ=ON; clang only). tools/fuzz configures, builds and runs one of them.
#
# The stage libraries (and our tinygltf build) get coverage instrumentation plus ASan/UBSan, so a memory error or
# undefined behaviour anywhere in proxycook's code, tinygltf or the header-only CGAL/Eigen code it instantiates is
# a crash the fuzzer reports. Debian's prebuilt Draco and OpenMesh libraries are not instrumented (crashes in them
# are still caught, silent out-of-bounds reads are not).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PROXYCOOK_FUZZ needs clang (configure with CC=clang CXX=clang++); found ${CMAKE_CXX_COMPILER_ID}")
endif()

# The sanitizers of the fuzz build. address,undefined is the default and what tools/test builds; the long campaigns
# (tools/fuzz with PROXYCOOK_FUZZ_FAST=1) also run a build with `undefined` only plus libstdc++'s bounds assertions
# (-D_GLIBCXX_ASSERTIONS), about twice the executions per second, and replay their corpus under ASan afterwards.
set(PROXYCOOK_FUZZ_SANITIZERS "address,undefined" CACHE STRING "-fsanitize= list of the fuzz targets and libraries")
set(proxycook_fuzz_sanitizers -fsanitize=${PROXYCOOK_FUZZ_SANITIZERS} -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
foreach(lib proxycook_common proxycook_io proxycook_skin proxycook_hull proxycook_mass proxycook_export proxycook_cook
            proxycook_tinygltf)
  if(NOT TARGET ${lib})
    continue()
  endif()
  get_target_property(lib_type ${lib} TYPE)
  if(lib_type STREQUAL "INTERFACE_LIBRARY")
    continue()
  endif()
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${proxycook_fuzz_sanitizers}
                         # CGAL's CMake adds -frounding-math, which clang 14 accepts but does not honour.
                         -Wno-unused-command-line-argument -Wno-ignored-optimization-argument
                         # the top level passes GCC's -Wno-restrict, unknown to clang
                         -Wno-unknown-warning-option)
  # The geometry stages are loops over doubles and integer counts: comparison tracing there (a third of all run time
  # in fuzz_hull, mostly in CGAL's and our numeric loops) buys the mutator nothing that edge coverage does not.
  if(lib STREQUAL "proxycook_hull" OR lib STREQUAL "proxycook_mass")
    target_compile_options(${lib} PRIVATE -fno-sanitize-coverage=trace-cmp)
  endif()
endforeach()
# Likewise SHA-256 (the source record's hash of every input): a sixth of fuzz_gltf_load's time with tracing.
set_source_files_properties("${CMAKE_SOURCE_DIR}/src/io/sha256.cpp" DIRECTORY "${CMAKE_SOURCE_DIR}"
                            PROPERTIES COMPILE_OPTIONS -fno-sanitize-coverage=trace-cmp)
# The one CGAL translation unit (the exact fallback of the predicates) gets no coverage at all: the edges inside
# CGAL's multiprecision arithmetic are not ours to explore, and with them every run carried thousands of extra
# features through libFuzzer's bookkeeping. Its callers' edges still see which exact branch was taken.
set_source_files_properties("${CMAKE_SOURCE_DIR}/src/hull/predicates.cpp" DIRECTORY "${CMAKE_SOURCE_DIR}"
                            PROPERTIES COMPILE_OPTIONS
                            "-fno-sanitize-coverage=inline-8bit-counters,indirect-calls,trace-cmp,pc-table")

# fuzz_NAME from NAME.cpp, linked with libFuzzer's main.
function(proxycook_fuzz_target name)
  add_executable(${name} ${name}.cpp fuzz_support.cpp)
  target_compile_options(${name} PRIVATE ${PROXYCOOK_WARNINGS} -Wno-unknown-warning-option -fsanitize=fuzzer
                         ${proxycook_fuzz_sanitizers})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${proxycook_fuzz_sanitizers})
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()

proxycook_fuzz_target(fuzz_gltf_load proxycook_io proxycook_skin proxycook_hull)
proxycook_fuzz_target(fuzz_draco proxycook_io proxycook_skin)
target_sources(fuzz_draco PRIVATE draco_glb.cpp scene_checks.cpp)
target_sources(fuzz_gltf_load PRIVATE scene_checks.cpp)
proxycook_fuzz_target(fuzz_hull proxycook_hull)
proxycook_fuzz_target(fuzz_mass proxycook_mass proxycook_hull)
proxycook_fuzz_target(fuzz_mesh_files proxycook_io proxycook_mass)
proxycook_fuzz_target(fuzz_recook proxycook_cook)

# Writes the Draco seed inputs of fuzz/corpus/fuzz_draco with our own encoder (tools/fuzz adds fresh ones each run).
add_executable(fuzz_draco_seeds draco_seeds.cpp draco_glb.cpp)
target_compile_options(fuzz_draco_seeds PRIVATE ${PROXYCOOK_WARNINGS} -Wno-unknown-warning-option
                       ${proxycook_fuzz_sanitizers})
target_link_options(fuzz_draco_seeds PRIVATE ${proxycook_fuzz_sanitizers})
target_include_directories(fuzz_draco_seeds PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(fuzz_draco_seeds PRIVATE proxycook_io)

# Replays: each target runs its seed corpus and every saved finding in fuzz/regressions/TARGET once (libFuzzer
# given files runs each and exits non-zero on a crash). `ctest --test-dir build-fuzz/fuzz`.
enable_testing()
foreach(target fuzz_gltf_load fuzz_draco fuzz_hull fuzz_mass fuzz_mesh_files fuzz_recook)
  file(GLOB replay_inputs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}/*"
       "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target}/*")
  if(target STREQUAL "fuzz_gltf_load")  # its seeds: the committed glTF test inputs, good and bad
    file(GLOB gltf_inputs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/testdata/*.gl*" "${CMAKE_SOURCE_DIR}/tests/bad/*.gl*")
    list(APPEND replay_inputs ${gltf_inputs})
  endif()
  if(replay_inputs)
    add_test(NAME replay_${target} COMMAND ${target} ${replay_inputs})
  endif()
endforeach()
