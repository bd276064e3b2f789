# the configs under configs/ are the defaults of every binary: embedded at configure time
set(DCADA_EMBEDDED_CONFIGS
  configs/envs/warehouse.pbtxt
  configs/envs/search_rescue.pbtxt
  configs/envs/mapping.pbtxt
  configs/envs/paper/warehouse.pbtxt
  configs/envs/paper/search_rescue.pbtxt
  configs/envs/paper/mapping.pbtxt
  configs/heterogeneity.pbtxt
  configs/stress.pbtxt
  configs/methods.pbtxt
  configs/experiments/default.pbtxt
  configs/experiments/custom_team.pbtxt
  configs/transport/qos.pbtxt
  configs/transport/loopback.xml
  configs/transport/lossy_1.xml
  configs/transport/lossy_5.xml
  configs/transport/lossy_20.xml
  configs/transport/udp.xml)
dcada_embed_files("${CMAKE_CURRENT_BINARY_DIR}/embedded_files.cc" ${DCADA_EMBEDDED_CONFIGS})

add_library(dcada_config
  tables.cc
  experiment.cc
  transport.cc
  checkpoint.cc
  internal/checker.cc
  internal/convert.cc
  internal/cyclone_fields.cc
  internal/embedded_tables.cc
  internal/locator.cc
  internal/method_fields.cc
  internal/text_source.cc
  internal/validate.cc
  "${CMAKE_CURRENT_BINARY_DIR}/embedded_files.cc")
add_library(dcada::config ALIAS dcada_config)
# the schema stays private: public headers use plain structs only
# (dcada::security for SHA-256 only: the checkpoints' content hash, docs/CONFIG.md §Checkpoints)
target_link_libraries(dcada_config PUBLIC dcada::sim dcada::nn PRIVATE dcada::schema dcada::security)
