# engine/study: the study definition (study_definition.h) and its parsing from TOML.
buckle_library(NAME study DEPS buckle_simulate tomlplusplus::tomlplusplus NLopt::nlopt)
