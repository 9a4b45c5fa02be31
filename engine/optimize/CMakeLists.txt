# engine/optimize: `buckle optimize` (NLopt over runs of the study's designs).
buckle_library(NAME optimize DEPS buckle_runner buckle_parallel NLopt::nlopt OpenMP::OpenMP_CXX)
