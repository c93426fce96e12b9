add_library(tipforge_test_support INTERFACE)
target_include_directories(tipforge_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(tipforge_test_support INTERFACE
  TIPFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TIPFORGE_BINARY_DIR="${PROJECT_BINARY_DIR}"
  TIPFORGE_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

foreach(module core io geometry contact cluster fit solid ros print stability plan report pipeline cli fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

if(TIPFORGE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
