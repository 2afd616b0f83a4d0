# One static library per module; target_link_libraries encodes the design's
# dependency direction (ARCHITECTURE.md), and each module's include root
# (heapflow_include_root, top-level CMakeLists.txt) holds its own folder only,
# so an include against the direction fails to build (tests/layering).
function(heapflow_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PUBLIC_LIBS" ${ARGN})
  add_library(hf_${name} STATIC ${M_SOURCES})
  heapflow_include_root(hf_${name} ${name} ${PROJECT_SOURCE_DIR}/src/${name})
  target_link_libraries(hf_${name} PUBLIC ${M_DEPS} ${M_PUBLIC_LIBS})
endfunction()

heapflow_module(core
  SOURCES core/ParticleStore.cpp core/Sha256.cpp core/Log.cpp core/Subnormals.cpp
          core/CoreShare.cpp
  PUBLIC_LIBS Eigen3::Eigen fmt::fmt OpenMP::OpenMP_CXX OpenSSL::Crypto)
heapflow_module(neighbor
  SOURCES neighbor/CellGrid.cpp neighbor/NeighborList.cpp
  DEPS hf_core)
heapflow_module(contact
  SOURCES contact/Restitution.cpp contact/Registry.cpp
  DEPS hf_neighbor)
include(contact/Models.cmake)
heapflow_contact_models(hf_contact) # one pass source per tangential model
heapflow_module(boundary
  SOURCES boundary/Walls.cpp boundary/Hopper.cpp boundary/HopperSurface.cpp boundary/Outlet.cpp boundary/RoughBase.cpp
  DEPS hf_contact)
heapflow_module(integrate
  SOURCES integrate/VelocityVerlet.cpp integrate/TimeStep.cpp
  DEPS hf_boundary)
heapflow_module(sim
  SOURCES sim/Simulation.cpp
  DEPS hf_integrate)
heapflow_module(scene
  SOURCES scene/SceneLoader.cpp scene/ContactReader.cpp scene/ContactDoc.cpp scene/TomlReader.cpp scene/Build.cpp scene/BuildChannel.cpp
          scene/Overrides.cpp
  DEPS hf_sim
  PUBLIC_LIBS tomlplusplus::tomlplusplus)
heapflow_module(observe
  SOURCES observe/CollisionObserver.cpp observe/SpeedRatioObserver.cpp observe/SettleObserver.cpp
          observe/HeapObserver.cpp observe/OutflowObserver.cpp
          observe/CoarseGrain.cpp observe/HeapSurfaces.cpp observe/FieldObserver.cpp
  DEPS hf_sim)

heapflow_module(analysis
  SOURCES analysis/LinearFit.cpp analysis/GrowthFit.cpp analysis/Steady.cpp
          analysis/WaveSpeeds.cpp analysis/Spectrum.cpp analysis/WaveDetection.cpp
          analysis/Bootstrap.cpp
  DEPS hf_core
  PUBLIC_LIBS ${FFTW3_LIBRARY})
# GCC 12 warns "'__Y' may be used uninitialized" inside its own avx512fintrin.h
# (_mm512_undefined_pd, GCC bug 105593, fixed in GCC 13) wherever Eigen's
# AVX-512 kernels are inlined: the fit's dense solver, with -march=native on an
# AVX-512 machine. Only that warning, only in this file, only for GCC < 13.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set_source_files_properties(analysis/GrowthFit.cpp PROPERTIES COMPILE_OPTIONS
                                                                -Wno-maybe-uninitialized)
endif()

heapflow_module(io
  SOURCES io/AtomicFile.cpp io/H5Handle.cpp io/UndoLog.cpp io/XdmfIndex.cpp io/RunWriter.cpp io/Checkpoint.cpp io/RunReader.cpp io/FrameView.cpp
  DEPS hf_observe)
target_include_directories(hf_io PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(hf_io PUBLIC ${HDF5_C_LIBRARIES})

add_library(hf_app STATIC app/Cli.cpp app/RunCommand.cpp app/RunLoop.cpp app/RunAnalysis.cpp app/Ensemble.cpp app/RunPool.cpp app/ReproducePlan.cpp app/Verdicts.cpp app/EnergyGuard.cpp app/SeriesCommand.cpp app/ObserverFactory.cpp
                          app/Summary.cpp app/Progress.cpp app/HtmlReport.cpp
                          app/SteerSession.cpp app/SteerScript.cpp)
heapflow_include_root(hf_app app ${PROJECT_SOURCE_DIR}/src/app)
target_link_libraries(hf_app PUBLIC hf_scene hf_observe hf_io hf_analysis CLI11::CLI11 nlohmann_json::nlohmann_json)
add_executable(heapflow app/main.cpp)
if(NOT HEAPFLOW_RENDER)
  # The CLI without the commands that draw (app/main.cpp).
  target_compile_definitions(heapflow PRIVATE HEAPFLOW_HAVE_RENDER=0)
  target_link_libraries(heapflow PRIVATE hf_app)
  return()
endif()
# The commands that draw (render/, VTK) are their own library, so the core
# and hf_app build and test without VTK (HEAPFLOW_RENDER=OFF).
find_package(MPI REQUIRED COMPONENTS C) # Debian: libopenmpi-dev; only `heapflow sweep` uses it
add_library(hf_app_render STATIC app/CliRender.cpp app/RenderCommand.cpp app/DemoCommand.cpp
                                 app/SweepCommand.cpp app/ReproduceCommand.cpp
                                 app/ReproduceReport.cpp app/ReproduceDoc.cpp app/StudyCommand.cpp)
target_link_libraries(hf_app_render PUBLIC hf_app hf_render MPI::MPI_C)
target_compile_definitions(hf_app_render PRIVATE HEAPFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(heapflow PRIVATE HEAPFLOW_HAVE_RENDER=1)
target_link_libraries(heapflow PRIVATE hf_app_render)
heapflow_render_executable(heapflow)
