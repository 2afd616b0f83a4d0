# The layering, checked: for each module a file that includes one of its own
# headers must build against the module alone, and a file that includes a
# header from a module it does not depend on (ARCHITECTURE.md) must fail with
# "No such file or directory" for that header. The probes are built by the
# test, not by the default build (EXCLUDE_FROM_ALL).
#   module | its own header | a header against the direction
set(layering_probes
  "core|core/Vec3.hpp|neighbor/CellGrid.hpp"
  "neighbor|neighbor/CellGrid.hpp|contact/ContactPass.hpp"
  "contact|contact/ContactPass.hpp|boundary/Walls.hpp"
  "boundary|boundary/Walls.hpp|integrate/TimeStep.hpp"
  "integrate|integrate/TimeStep.hpp|sim/Simulation.hpp"
  "sim|sim/Simulation.hpp|scene/SceneSpec.hpp"
  "scene|scene/SceneSpec.hpp|app/RunCommand.hpp"
  "observe|observe/Observer.hpp|io/RunWriter.hpp"
  "analysis|analysis/GrowthFit.hpp|observe/Observer.hpp"
  "io|io/RunWriter.hpp|app/RunCommand.hpp"
  "app|app/RunCommand.hpp|render/Canvas.hpp")
set(layering_args "")
foreach(probe IN LISTS layering_probes)
  string(REPLACE "|" ";" fields "${probe}")
  list(GET fields 0 module)
  list(GET fields 1 own)
  list(GET fields 2 above)
  foreach(kind ok bad)
    set(header ${own})
    if(kind STREQUAL "bad")
      set(header ${above})
    endif()
    set(source ${CMAKE_CURRENT_BINARY_DIR}/${kind}_${module}.cpp)
    file(CONFIGURE OUTPUT ${source} CONTENT "#include \"${header}\"\n")
    add_library(layering_${kind}_${module} OBJECT EXCLUDE_FROM_ALL ${source})
    target_link_libraries(layering_${kind}_${module} PRIVATE hf_${module})
  endforeach()
  list(APPEND layering_args "${module}:${above}")
endforeach()
add_test(NAME Layering.AnIncludeAgainstTheDirectionFailsToBuild
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check.sh ${PROJECT_BINARY_DIR} ${layering_args})
set_tests_properties(Layering.AnIncludeAgainstTheDirectionFailsToBuild PROPERTIES TIMEOUT 300)
