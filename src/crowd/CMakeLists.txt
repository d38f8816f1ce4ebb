add_library(troupe_crowd STATIC
  bench.cpp
  cage_binding.cpp
  cage_convert.cpp
  cage_ops.cpp
  cage_transform.cpp
  clip_variety.cpp
  data_check.cpp
  dense_qp.cpp
  temporal_editor.cpp
  time_track.cpp
  track_fit.cpp
  track_order.cpp
  cage_triangulate.cpp
  collision.cpp
  collision_avoidance.cpp
  concave_hull.cpp
  export_bvh.cpp
  export_csv.cpp
  export_gltf.cpp
  export_scene.cpp
  foot_contacts.cpp
  full_body.cpp
  homography.cpp
  locomotion.cpp
  mvc.cpp
  polygon.cpp
  generate.cpp
  group_clip.cpp
  edit_ops.cpp
  edit_session.cpp
  import.cpp
  laplacian_editor.cpp
  obsmat.cpp
  obstacle_push.cpp
  proximity.cpp
  scene.cpp
  scene_json.cpp
  selection.cpp
  spatial_editor.cpp
  stitch.cpp
  trajectory_csv.cpp
  trajectory_format.cpp
  trajectory_text.cpp
)
target_include_directories(troupe_crowd PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(troupe_crowd PUBLIC troupe_motion troupe_crowd_snapback
                      PRIVATE troupe_crowd_sdp troupe_warnings nlohmann_json::nlohmann_json)

# CGAL (constrained Delaunay triangulation) is used by cage_triangulate.cpp
# only; Eigen by the solvers' .cpp files only. OpenMP splits the path
# update p̂ = Λ·v̂ over the cores.
find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)

# The snapback solvers (eq. 4.8): the problem and ADMM (snapback.cpp), and
# the thesis's SDP relaxation solved by CSDP (snapback_sdp.cpp), each its own
# library so that CSDP's C headers, its LAPACK/BLAS and -lsdp stay with the
# one file that uses them; the editor (spatial_editor.cpp) links both.
add_library(troupe_crowd_snapback STATIC snapback.cpp)
target_link_libraries(troupe_crowd_snapback PUBLIC troupe_base PRIVATE troupe_warnings Eigen3::Eigen)
target_compile_definitions(troupe_crowd_snapback PRIVATE EIGEN_DONT_PARALLELIZE)

# CSDP: Debian libsdp-dev (<csdp/declarations.h>, libsdp), scripts/install-deps.sh.
find_path(CSDP_INCLUDE_DIR csdp/declarations.h REQUIRED)
find_library(CSDP_LIBRARY sdp REQUIRED)
find_package(LAPACK REQUIRED)
add_library(troupe_crowd_sdp STATIC snapback_sdp.cpp)
target_include_directories(troupe_crowd_sdp PRIVATE ${CSDP_INCLUDE_DIR})
target_link_libraries(troupe_crowd_sdp PUBLIC troupe_crowd_snapback
                      PRIVATE troupe_warnings Eigen3::Eigen ${CSDP_LIBRARY} LAPACK::LAPACK m)
target_compile_definitions(troupe_crowd_sdp PRIVATE EIGEN_DONT_PARALLELIZE)
target_link_libraries(troupe_crowd PRIVATE CGAL::CGAL Eigen3::Eigen OpenMP::OpenMP_CXX)
# OpenMP is for our own parallel loops; Eigen's small products must not
# spawn threads of their own (a loss at these sizes, and worse on a busy machine).
target_compile_definitions(troupe_crowd PRIVATE EIGEN_DONT_PARALLELIZE)
