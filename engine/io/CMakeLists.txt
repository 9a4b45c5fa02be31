buckle_library(NAME io DEPS hdf5::hdf5_cpp hdf5::hdf5 nlohmann_json::nlohmann_json buckle_numerics)

# SHA-256 of the study text (study_hash.cc) through OpenSSL's EVP interface (Debian: libssl-dev).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(buckle_io PRIVATE OpenSSL::Crypto)

# The results schemas (results_schema/results.v<N>.json: the current version, which the writer
# creates, and every older one buckle still reads) are compiled into the library as raw string
# literals, so that the writer and `buckle check-results` never read the source tree at run
# time. Editing a JSON re-runs the configure step (CMAKE_CONFIGURE_DEPENDS).
foreach(_v 1 2)
  set(_buckle_schema ${PROJECT_SOURCE_DIR}/results_schema/results.v${_v}.json)
  file(READ ${_buckle_schema} BUCKLE_RESULTS_SCHEMA_V${_v})
  string(FIND "${BUCKLE_RESULTS_SCHEMA_V${_v}}" ")buckle_schema\"" _buckle_schema_delimiter)
  if(NOT _buckle_schema_delimiter EQUAL -1)
    message(FATAL_ERROR "${_buckle_schema} contains the raw-string delimiter )buckle_schema\"")
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_buckle_schema})
endforeach()
configure_file(results_schema_text.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/results_schema_text.h @ONLY)
target_include_directories(buckle_io PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
