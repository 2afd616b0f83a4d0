# heapflow-ui: GLFW + OpenGL 3 + Dear ImGui (Debian's libimgui-dev, libglfw3-dev).
# Optional: without those packages the rest of heapflow builds as before.
find_package(glfw3 3.3 QUIET)
find_library(IMGUI_LIBRARY imgui)
find_library(STB_LIBRARY stb) # libimgui.a needs stb_truetype and stb_rect_pack (libstb-dev)
find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui)
set(IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
if(NOT glfw3_FOUND OR NOT IMGUI_LIBRARY OR NOT STB_LIBRARY OR NOT IMGUI_INCLUDE_DIR
   OR NOT EXISTS ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp)
  message(STATUS "heapflow-ui: not built (needs libimgui-dev and libglfw3-dev: scripts/setup)")
  set(HEAPFLOW_HAVE_UI OFF PARENT_SCOPE)
  return()
endif()
set(HEAPFLOW_HAVE_UI ON PARENT_SCOPE)

# The two backends, compiled from the examples Debian ships (not ours: no -Werror).
add_library(hf_imgui_backends STATIC ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp
                                     ${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
target_include_directories(hf_imgui_backends SYSTEM PUBLIC ${IMGUI_INCLUDE_DIR}
                                                           ${IMGUI_INCLUDE_DIR}/backends)
target_compile_options(hf_imgui_backends PRIVATE -w)
# Not ours, so not instrumented: ImGui's OpenGL loader indexes one past its
# array of 53 function pointers (imgui_impl_opengl3_loader.h:751, its union
# trick), which UBSan's bounds check reports at every start.
if(HEAPFLOW_SANITIZE)
  target_compile_options(hf_imgui_backends PRIVATE -fno-sanitize=undefined)
endif()
target_link_libraries(hf_imgui_backends PUBLIC ${IMGUI_LIBRARY} ${STB_LIBRARY} glfw ${CMAKE_DL_LIBS})

add_executable(heapflow-ui main.cpp App.cpp Controls.cpp GlWindow.cpp SceneView.cpp)
target_link_libraries(heapflow-ui PRIVATE hf_app_render hf_imgui_backends)
heapflow_render_executable(heapflow-ui)
