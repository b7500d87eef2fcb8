# hal/: one small interface per device class (include/footing/hal/), and a backend
# folder per implementation. Each backend folder adds its own library and is linked
# into footing::hal here; footing::hal is what platform links.
footing_library(hal_interfaces MODULE hal ALLOWED core PUBLIC_LIBS footing::core)

set(backends "")
foreach(part pixel_format hokuyo tilt gpio v4l2 socketcan sim sim_can sim_camera)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
    list(APPEND backends footing::hal_${part})
  endif()
endforeach()

footing_library(hal MODULE hal ALLOWED core PUBLIC_LIBS footing::hal_interfaces ${backends})

footing_add_part_tools(hokuyo tilt gpio v4l2 socketcan sim sim_can sim_camera)
