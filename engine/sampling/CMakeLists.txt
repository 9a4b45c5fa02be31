# engine/sampling: the sample plan of a sweep (its random streams: numerics/random_stream.h).
buckle_library(NAME sampling DEPS buckle_study)
target_link_libraries(buckle_sampling PRIVATE Boost::headers)  # boost::random::sobol
