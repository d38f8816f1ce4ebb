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
  snapback.cpp
  spatial_editor.cpp
  stitch.cpp
  trajectory_csv.cpp
  trajectory_format.cpp
  trajectory_text.cpp
)
target_include_directories(troupe_crowd PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(troupe_crowd PUBLIC troupe_motion PRIVATE troupe_warnings nlohmann_json::nlohmann_json)

# CGAL (constrained Delaunay triangulation) is used by cage_triangulate.cpp
# only; Eigen by the solvers' .cpp files only. OpenMP splits the path
# update p̂ = Λ·v̂ over the cores.
find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
target_link_libraries(troupe_crowd PRIVATE CGAL::CGAL Eigen3::Eigen OpenMP::OpenMP_CXX)
# OpenMP is for our own parallel loops; Eigen's small products must not
# spawn threads of their own (a loss at these sizes, and worse on a busy machine).
target_compile_definitions(troupe_crowd PRIVATE EIGEN_DONT_PARALLELIZE)
