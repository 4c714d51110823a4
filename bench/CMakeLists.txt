# Benchmarks (configure with -DPROXYCOOK_BENCH=ON; run them all with tools/bench). One executable per bench/*.cpp,
# named after the file (bench_full_hull.cpp -> bench_full_hull), each linked to the hull and mass stages and to the
# peers it is compared with: CGAL, qhull (libqhull_r, reentrant) and Bullet's LinearMath in double precision
# (btConvexHullComputer, Melax's HullLibrary). Benchmark-only dependencies: tools/setup --bench installs them.

find_library(PROXYCOOK_QHULL_R_LIBRARY qhull_r REQUIRED)
find_path(PROXYCOOK_QHULL_R_INCLUDE_DIR libqhull_r/libqhull_r.h REQUIRED)
add_library(proxycook_bench_qhull INTERFACE)
target_include_directories(proxycook_bench_qhull SYSTEM INTERFACE "${PROXYCOOK_QHULL_R_INCLUDE_DIR}")
target_link_libraries(proxycook_bench_qhull INTERFACE "${PROXYCOOK_QHULL_R_LIBRARY}")

# Debian's BulletConfig*.cmake carry relative paths, so find the library directly. The float64 build must be used
# with BT_USE_DOUBLE_PRECISION (btScalar = double), matching proxycook's double input.
find_library(PROXYCOOK_LINEARMATH_LIBRARY NAMES LinearMath-float64 REQUIRED)
find_path(PROXYCOOK_BULLET_INCLUDE_DIR LinearMath/btConvexHullComputer.h PATHS /usr/include/bullet REQUIRED)
add_library(proxycook_bench_bullet INTERFACE)
target_include_directories(proxycook_bench_bullet SYSTEM INTERFACE "${PROXYCOOK_BULLET_INCLUDE_DIR}")
target_compile_definitions(proxycook_bench_bullet INTERFACE BT_USE_DOUBLE_PRECISION)
target_link_libraries(proxycook_bench_bullet INTERFACE "${PROXYCOOK_LINEARMATH_LIBRARY}")

file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(source ${bench_sources})
  get_filename_component(name "${source}" NAME_WE)
  add_executable(${name} "${source}")
  target_compile_options(${name} PRIVATE ${PROXYCOOK_WARNINGS})
  target_link_libraries(${name} PRIVATE proxycook_hull proxycook_mass proxycook_common CGAL::CGAL
                        proxycook_bench_qhull proxycook_bench_bullet)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
endforeach()

# bench_cook times the whole proxycook process (and the generator's 1M-vertex character).
if(TARGET bench_cook)
  add_dependencies(bench_cook proxycook proxycook_gen_testdata)
  target_compile_definitions(bench_cook PRIVATE PROXYCOOK_BINARY="$<TARGET_FILE:proxycook>"
                             PROXYCOOK_GENERATOR="$<TARGET_FILE:proxycook_gen_testdata>"
                             PROXYCOOK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

# bench_simplified_corpus cooks every corpus model with proxycook (--hull full), runs
# bench/jolt_simplified_volume.mjs (node, jolt-physics from node_modules) and reads both outputs as JSON.
if(TARGET bench_simplified_corpus)
  add_dependencies(bench_simplified_corpus proxycook)
  target_link_libraries(bench_simplified_corpus PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(bench_simplified_corpus PRIVATE PROXYCOOK_BINARY="$<TARGET_FILE:proxycook>"
                             PROXYCOOK_SOURCE_DIR="${CMAKE_SOURCE_DIR}" PROXYCOOK_CORPUS_DIR="${PROXYCOOK_CORPUS_DIR}")
endif()

# bench_primitives cooks every corpus character in-process (keeping each body's points) and times the primitive
# fits against the full hull of the same points.
if(TARGET bench_primitives)
  target_link_libraries(bench_primitives PRIVATE proxycook_cook proxycook_io)
  target_compile_definitions(bench_primitives PRIVATE PROXYCOOK_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             PROXYCOOK_CORPUS_DIR="${PROXYCOOK_CORPUS_DIR}")
endif()
