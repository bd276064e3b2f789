# DDS Security's files (identity and permissions CAs, identities, signed governance and
# permissions) made and checked with OpenSSL's libcrypto (docs/SECURITY.md)
add_library(dcada_security pki.cc)
add_library(dcada::security ALIAS dcada_security)
target_include_directories(dcada_security PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dcada_security PUBLIC dcada::options PRIVATE dcada::core OpenSSL::Crypto ${CMAKE_DL_LIBS})
