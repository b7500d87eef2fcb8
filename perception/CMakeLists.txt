# perception/: pure computation on plain structs (no OS or device headers).
# Each part is its own library in its own folder; footing::perception links them all.
add_subdirectory(core)

set(parts "")
foreach(part geometry tilt intensity segmentation pipeline mapping obstacles objects localisation)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
    list(APPEND parts footing::perception_${part})
  endif()
endforeach()

footing_library(perception MODULE perception ALLOWED core PUBLIC_LIBS footing::core ${parts})

footing_add_part_tools(geometry intensity segmentation pipeline obstacles objects)
