add_library(dcada_sim
  params.cc
  geometry.cc
  sensors.cc
  stress.cc
  world.cc
  warehouse_task.cc
  search_rescue_task.cc
  mapping_task.cc
  task.cc)
add_library(dcada::sim ALIAS dcada_sim)
target_link_libraries(dcada_sim PUBLIC dcada::core)
