add_library(dcada_sim
  params.cc
  geometry.cc
  sensors.cc
  ray_kernel.cc
  stress.cc
  world.cc
  warehouse_task.cc
  search_rescue_task.cc
  mapping_task.cc
  task.cc)
add_library(dcada::sim ALIAS dcada_sim)
target_link_libraries(dcada_sim PUBLIC dcada::core)
# the ray arithmetic's std::sqrt without the errno check: lets the kernel vectorise it and
# spares the one-ray reference a library call per missed ray; no value changes (ray_kernel.cc)
set_source_files_properties(ray_kernel.cc geometry.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
