add_executable(bench_dense_bed bench_dense_bed.cpp)
target_link_libraries(bench_dense_bed PRIVATE hf_scene CLI11::CLI11)
target_compile_definitions(bench_dense_bed PRIVATE HEAPFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(HEAPFLOW_RENDER)
  add_executable(bench_render bench_render.cpp)
  heapflow_render_executable(bench_render)
endif()

add_executable(bench_peer_scenes bench_peer_scenes.cpp)
target_link_libraries(bench_peer_scenes PRIVATE hf_sim CLI11::CLI11)

add_executable(bench_dense_pile bench_dense_pile.cpp)
target_link_libraries(bench_dense_pile PRIVATE hf_scene CLI11::CLI11)
target_compile_definitions(bench_dense_pile PRIVATE HEAPFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
