# protobuf schemas of the configs and checkpoints. The generated code gets no project warning
# flags (dcada::options is not linked) and its headers are a SYSTEM include, so that warning-strict
# code can include them cleanly as "common/schema/<name>.pb.h".
set(DCADA_SCHEMA_PROTOS
  env_params.proto
  sensors.proto
  methods.proto
  experiment.proto
  checkpoint.proto
  transport.proto
  sweep_plan.proto
  launch_plan.proto)

set(DCADA_SCHEMA_GEN_ROOT "${CMAKE_CURRENT_BINARY_DIR}/gen")
set(DCADA_SCHEMA_GEN_DIR "${DCADA_SCHEMA_GEN_ROOT}/common/schema")
file(MAKE_DIRECTORY "${DCADA_SCHEMA_GEN_DIR}")

add_library(dcada_schema STATIC ${DCADA_SCHEMA_PROTOS})
add_library(dcada::schema ALIAS dcada_schema)
protobuf_generate(TARGET dcada_schema LANGUAGE cpp PROTOC_OUT_DIR "${DCADA_SCHEMA_GEN_DIR}")
target_include_directories(dcada_schema SYSTEM PUBLIC "${DCADA_SCHEMA_GEN_ROOT}")
target_link_libraries(dcada_schema PUBLIC protobuf::libprotobuf)
