set(FOCUSJET_HAVE_PETSC ${FOCUSJET_WITH_PETSC})
set(FOCUSJET_HAVE_MPI ${FOCUSJET_WITH_MPI})
configure_file(build_info.hpp.in ${CMAKE_BINARY_DIR}/generated/common/build_info.hpp)

add_library(focusjet_common STATIC schema.cpp output.cpp registry.cpp scene.cpp format.cpp
            parallel.cpp batch.cpp)
target_include_directories(focusjet_common PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_include_directories(focusjet_common SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(focusjet_common PUBLIC focusjet_options nlohmann_json::nlohmann_json
                      ${HDF5_C_LIBRARIES} OpenMP::OpenMP_CXX
                      PRIVATE tomlplusplus::tomlplusplus)
target_compile_definitions(focusjet_common PUBLIC ${HDF5_DEFINITIONS})
if(FOCUSJET_WITH_MPI)
  target_link_libraries(focusjet_common PUBLIC MPI::MPI_CXX)
endif()
