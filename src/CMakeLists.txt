# Modules in dependency order (docs/architecture.md, "Modules and dependency order"). Each folder that exists is a
# module with its own CMakeLists.txt calling tipforge_add_module().
foreach(module core lp io geometry contact cluster fit solid ros print stability stage_files plan report pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
