buckle_library(NAME control DEPS buckle_model buckle_numerics)
