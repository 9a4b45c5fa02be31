buckle_library(NAME simulate DEPS buckle_control)
