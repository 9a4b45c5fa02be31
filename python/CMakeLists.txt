# The Python module `buckle` (pybind11), linked against the engine's libraries; it lands in
# <build>/python so that PYTHONPATH=<build>/python /usr/bin/python3 -c "import buckle" works.
pybind11_add_module(buckle_python MODULE ${CMAKE_CURRENT_SOURCE_DIR}/buckle_module.cc
                    ${CMAKE_CURRENT_SOURCE_DIR}/summary_dict.cc)
set_target_properties(buckle_python PROPERTIES OUTPUT_NAME buckle
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(buckle_python PRIVATE buckle_optimize buckle_runner buckle_parallel buckle_io
                      nlohmann_json::nlohmann_json buckle_warnings)
