cmake_minimum_required(VERSION 3.25)
# C is listed because VTK's CMake config (render/, later) pulls in MPI::MPI_C.
project(heapflow VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(HEAPFLOW_WERROR "Treat warnings as errors" OFF)
option(HEAPFLOW_TESTS "Build the tests" ON)
option(HEAPFLOW_BENCH "Build the benchmarks" ON)
# OFF: the core, the CLI without its drawing commands (render, demo, sweep,
# reproduce, study) and the core tests, with no VTK, OSMesa, MPI or ImGui.
option(HEAPFLOW_RENDER "Build render/, the commands that draw and the front end" ON)
set(HEAPFLOW_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined")

add_compile_options(-Wall -Wextra)
# GCC 12 reports false -Wrestrict errors inside libstdc++'s std::string at -O3
# (GCC bug 105329, fixed in GCC 13).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(HEAPFLOW_WERROR)
  add_compile_options(-Werror)
endif()
if(HEAPFLOW_SANITIZE)
  add_compile_options(-fsanitize=${HEAPFLOW_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${HEAPFLOW_SANITIZE})
  # GCC's flow-based uninitialised-use warnings are known to misfire under
  # the sanitizers' instrumentation (GCC's manual, -Wmaybe-uninitialized):
  # at -O1 they flag std::variant's copy and GCC 12's own avx512fintrin.h.
  # The release build keeps both warnings as errors.
  add_compile_options(-Wno-maybe-uninitialized -Wno-uninitialized)
endif()
# Bit-for-bit results: no fused multiply-add contraction that could differ between
# code paths, and no fast-math reassociation.
add_compile_options(-ffp-contract=off)
# sqrt as one instruction (no errno branch), so the contact law's SIMD loop
# vectorises; the results are the same correctly rounded square roots.
# -fno-trapping-math lets the vectoriser turn the laws' selects into blends
# (no FP exception is ever trapped here; every value is still IEEE-rounded).
add_compile_options(-fno-math-errno -fno-trapping-math)
# The instruction set to compile for: by default the build machine's own
# ("native"), as heapflow is built where it runs (scripts/setup). On the peers'
# scenes on an AVX-512 machine it was faster than x86-64-v3 (AVX2): x1.13 on
# the bed and x1.21 on the incline in paired runs (docs/performance-levers.md);
# docs/performance.md times both builds.
# Results are the same bit for bit at any width, since every lane does the
# same IEEE operations and contraction is off. Set "x86-64-v3" for binaries
# that run on any AVX2 machine, or "" for the compiler's portable default (SSE2).
set(HEAPFLOW_ARCH "native" CACHE STRING "Value of -march, or empty for the compiler's default")
if(HEAPFLOW_ARCH)
  add_compile_options(-march=${HEAPFLOW_ARCH})
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# Serial HDF5: Debian's VTK links libhdf5_serial, and libvtk9-dev also installs
# the OpenMPI build; two HDF5 libraries in one process would clash.
set(HDF5_PREFER_PARALLEL FALSE)
find_library(FFTW3_LIBRARY fftw3 REQUIRED) # Debian: libfftw3-dev (double precision)
find_package(HDF5 REQUIRED COMPONENTS C) # Debian: libhdf5-dev (serial)
if(HDF5_IS_PARALLEL)
  message(FATAL_ERROR "found a parallel HDF5 (${HDF5_C_INCLUDE_DIRS}); heapflow needs the serial one")
endif()

# Each module exposes only its own folder, through an include root of its
# own that holds one link to it: build/include/<module>/<module> -> its
# sources. So "contact/X.hpp" is found from contact and from the modules that
# link it, never from a module below.
function(heapflow_include_root target folder source)
  set(root ${PROJECT_BINARY_DIR}/include/${folder})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${source} ${root}/${folder} SYMBOLIC)
  target_include_directories(${target} PUBLIC ${root})
endfunction()

# render/ first: it defines heapflow_render_executable(), which src/app uses.
if(HEAPFLOW_RENDER)
  add_subdirectory(render)
endif()
add_subdirectory(src)
set(HEAPFLOW_HAVE_UI OFF)
if(HEAPFLOW_RENDER)
  add_subdirectory(ui) # optional: sets HEAPFLOW_HAVE_UI
endif()

if(HEAPFLOW_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(HEAPFLOW_BENCH)
  add_subdirectory(bench)
endif()
