# Tests of the triangle-mesh walls, STL I/O, builders and the LAMMPS data reader (granular/mesh/).
find_package(ZLIB REQUIRED)
if(TARGET focusjet_granular_mesh)
  focusjet_add_gtest(NAME mesh_wall_tests
                     SOURCES mesh_plane_test.cpp mesh_box_test.cpp mesh_tube_test.cpp
                             mesh_motion_test.cpp
                     LABELS verification TIMEOUT 120 LIBS focusjet_granular_mesh)
  focusjet_add_gtest(NAME mesh_near_wall_tests SOURCES mesh_near_wall_test.cpp
                     LABELS verification TIMEOUT 120 LIBS focusjet_granular_mesh)
  focusjet_add_gtest(NAME mesh_io_tests
                     SOURCES mesh_stl_test.cpp mesh_lammps_data_test.cpp
                     LABELS unit TIMEOUT 120 LIBS focusjet_granular_mesh ZLIB::ZLIB)
  # Optional comparison with the LIGGGHTS baseline (FOCUSJET_DEM_BASELINE); label `anchor` keeps
  # it out of the default suite; run explicitly it fails saying what to set.
  focusjet_add_gtest(NAME mesh_anchor_tests SOURCES mesh_anchor_test.cpp
                     LABELS verification anchor TIMEOUT 120 LIBS focusjet_granular_mesh ZLIB::ZLIB)
endif()
