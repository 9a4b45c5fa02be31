# engine/sampling: the sample plan of a sweep and the samples' random streams.
buckle_library(NAME sampling DEPS buckle_study)
target_link_libraries(buckle_sampling PRIVATE Boost::headers)  # boost::random::sobol
