# render/: VTK 9.1 drawing through an OSMesa context (docs/references.md, "Rendering").
# Depends on io (frames, series), analysis and core; nothing in src/ depends on it.
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonTransforms FiltersSources ImagingCore
  RenderingCore RenderingOpenGL2 RenderingAnnotation RenderingFreeType
  RenderingContext2D RenderingContextOpenGL2 ChartsCore IOImage IOMovie IOOggTheora ImagingCore)
find_library(OSMESA_LIBRARY OSMesa REQUIRED) # Debian: libosmesa6-dev

add_library(hf_render STATIC OsMesaContext.cpp Canvas.cpp ColorMap.cpp SceneGeometry.cpp Snapshot.cpp
                              Chart.cpp Figures.cpp StudyFigures.cpp Movie.cpp ImageCompare.cpp)
heapflow_include_root(hf_render render ${CMAKE_CURRENT_SOURCE_DIR})
# OSMesa first: its gl* symbols must win over glvnd's libGL stubs, which would
# dispatch to no context (vtk-osmesa.md).
target_link_libraries(hf_render PUBLIC ${OSMESA_LIBRARY} hf_io hf_analysis nlohmann_json::nlohmann_json
                                       ${VTK_LIBRARIES}
                                       ${CMAKE_DL_LIBS})
vtk_module_autoinit(TARGETS hf_render MODULES ${VTK_LIBRARIES})

# The GLX shim must live in the executable, whose symbols are exported, so
# GLEW's calls resolve to it: link this object library into every program
# that renders and set ENABLE_EXPORTS on it (heapflow_render_executable).
add_library(hf_render_glx OBJECT GlxShim.cpp)
target_link_libraries(hf_render_glx PRIVATE ${OSMESA_LIBRARY})
function(heapflow_render_executable target)
  target_sources(${target} PRIVATE $<TARGET_OBJECTS:hf_render_glx>)
  target_link_libraries(${target} PRIVATE ${OSMESA_LIBRARY} hf_render)
  set_target_properties(${target} PROPERTIES ENABLE_EXPORTS ON)
endfunction()
