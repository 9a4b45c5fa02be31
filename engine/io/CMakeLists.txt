buckle_library(NAME io DEPS buckle_model hdf5::hdf5_cpp hdf5::hdf5 nlohmann_json::nlohmann_json)
