buckle_library(NAME io DEPS hdf5::hdf5_cpp hdf5::hdf5 nlohmann_json::nlohmann_json)

# SHA-256 of the study text (study_hash.cc) through OpenSSL's EVP interface (Debian: libssl-dev).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(buckle_io PRIVATE OpenSSL::Crypto)

# The results schema (results_schema/results.v1.json) is compiled into the library as a raw
# string literal, so that the writer and `buckle check-results` never read the source tree at
# run time. Editing the JSON re-runs the configure step (CMAKE_CONFIGURE_DEPENDS).
set(_buckle_schema_v1 ${PROJECT_SOURCE_DIR}/results_schema/results.v1.json)
file(READ ${_buckle_schema_v1} BUCKLE_RESULTS_SCHEMA_V1)
string(FIND "${BUCKLE_RESULTS_SCHEMA_V1}" ")buckle_schema_v1\"" _buckle_schema_delimiter)
if(NOT _buckle_schema_delimiter EQUAL -1)
  message(FATAL_ERROR "${_buckle_schema_v1} contains the raw-string delimiter )buckle_schema_v1\"")
endif()
configure_file(results_schema_text.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/results_schema_text.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_buckle_schema_v1})
target_include_directories(buckle_io PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
